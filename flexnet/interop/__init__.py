"""Hand-offs to other tools (optional extras); nothing here is imported by the core."""
