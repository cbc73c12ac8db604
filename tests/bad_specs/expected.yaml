# The bad-spec corpus: file -> the message fragment flexnet must give and where.
# line/col: 1-based position of the offending text (null: the error is about the whole
# file).  stage: where the library raises SpecError: 'load' (flexnet.load) or 'analyze'
# (flexnet.analyze: loads at or above buckling are found by counting).  Every case
# must also give exit code 2 and `file:line:col: message` from the CLI, no traceback.
# Cases that need big or binary files (huge, not UTF-8, a directory, missing) are made
# by tests/test_bad_specs.py in a temporary directory.
yaml_unclosed_bracket: {message: "expected ',' or ']'", line: 4, col: 4}
yaml_missing_colon: {message: "could not find expected ':' after this key", line: 2, col: 1}
yaml_bad_indentation: {message: "expected the end of an indented block", line: 4, col: 4}
tab_indentation: {message: "tab character used for indentation", line: 3, col: 1}
top_level_list: {message: "the top level of a spec must be a mapping of keys to values, got a list", line: 1, col: 1}
top_level_scalar: {message: "the top level of a spec must be a mapping of keys to values, got a string", line: 1, col: 1}
two_documents: {message: "a spec must be a single YAML document", line: 7, col: 1}
empty_file: {message: "the spec is empty", line: null}
comments_only: {message: "the spec is empty", line: null}
duplicate_top_key: {message: "duplicate key 'dofs' (first defined at line 1)", line: 7, col: 1}
duplicate_node: {message: "duplicate key 'a' (first defined at line 3)", line: 5, col: 3}
unknown_top_key: {message: "unknown key 'nodez' in the spec; did you mean 'nodes'?", line: 2, col: 1}
unknown_kind: {message: "unknown element kind 'beem'; did you mean 'beam'?", line: 6, col: 13}
unknown_element_key: {message: "unknown key 'masss' in beam 'e'; did you mean 'mass'?", line: 6, col: 50}
unknown_port_key: {message: "unknown key 'actuater' in port 'tip'; did you mean 'actuator'?", line: 10, col: 9}
unknown_parameter_key: {message: "unknown key 'maximum' in parameter 'L'; did you mean 'max'?", line: 2, col: 19}
unknown_dof: {message: "unknown DOF 'rzz'; did you mean 'rz'?", line: 1, col: 12}
unknown_support_word: {message: "did you mean 'clamped'?", line: 8, col: 6}
missing_kind: {message: "element 'e' has no 'kind'", line: 6, col: 6}
missing_mass: {message: "beam 'e' is missing 'mass'", line: 6, col: 6}
missing_nodes_section: {message: "the spec has no 'nodes'", line: 1, col: 1}
missing_elements_section: {message: "the spec has no 'elements'", line: 1, col: 1}
extra_node_in_beam: {message: "nodes must list 2 node(s), got 3", line: 7, col: 26}
extra_coordinate: {message: "node 'a' needs 2 or 3 coordinates, got 4", line: 3, col: 6}
nodes_is_a_list: {message: "nodes must be a mapping, got a list", line: 2, col: 8}
coordinate_is_mapping: {message: "coordinate of node 'a' must be a number or an expression, got a mapping", line: 3, col: 10}
stiffness_is_list: {message: "EI must be a number or an expression, got a list", line: 6, col: 38}
stiffness_is_boolean: {message: "EI must be a number or an expression, got a boolean", line: 6, col: 38}
stiffness_is_null: {message: "EI must be a number or an expression, got nothing (null)", line: 6, col: 38}
quoted_number: {message: "EI is a number written as a string ('2.5e3')", line: 6, col: 38}
quoted_coordinate: {message: "coordinate of node 'b' is a number written as a string ('1')", line: 4, col: 7}
nan_value: {message: "EI must be a finite number, got nan", line: 6, col: 38}
inf_value: {message: "mass must be a finite number, got -inf", line: 6, col: 47}
inf_coordinate: {message: "coordinate of node 'b' must be a finite number, got inf", line: 4, col: 7}
nan_from_expression: {message: "overflow in 'big * 10'", line: 8, col: 38}
zero_length: {message: "beam 'e' has zero length (nodes 'a' and 'b' coincide)", line: 6, col: 26}
zero_length_from_parameter: {message: "beam 'e' has zero length", line: 8, col: 26}
negative_stiffness: {message: "EI must be positive, got -3", line: 6, col: 38}
zero_stiffness: {message: "EI must be positive, got 0", line: 6, col: 38}
negative_mass: {message: "mass must be positive, got -1", line: 6, col: 47}
negative_mass_from_parameter: {message: "mass must be positive, got -6 (rho = -2", line: 8, col: 47}
negative_spring: {message: "spring 'k': stiffness must be positive, got -5", line: 7, col: 53}
zero_point_mass: {message: "point_mass 'm': mass must be positive, got 0", line: 7, col: 40}
negative_tension: {message: "string 's': tension must be positive, got -1", line: 6, col: 45}
negative_body_mass: {message: "rigid_body 'h': mass must be zero or positive, got -1", line: 7, col: 40}
negative_inertia: {message: "rotary_inertia 'j': inertia must be zero or positive, got -0.5", line: 7, col: 47}
unsymmetric_inertia: {message: "inertia must be a symmetric tensor", line: 7, col: 52}
unknown_node_in_element: {message: "unknown node 'c' in beam 'e'", line: 6, col: 30}
unknown_node_in_support: {message: "unknown node 'bb' in supports; did you mean 'b'?", line: 8, col: 3}
unknown_parameter: {message: "unknown parameter 'EIO' in expression 'EIO'; did you mean 'EI0'?", line: 8, col: 38}
cyclic_parameters: {message: "cyclic definition: a1 -> b1 -> c1 -> a1", line: 2, col: 3}
self_referential_parameter: {message: "cyclic definition: L -> L", line: 2, col: 3}
expr_import: {message: "attribute access is not allowed in expressions", line: 6, col: 38}
expr_attribute: {message: "attribute access is not allowed in expressions: 'math.pi'", line: 6, col: 38}
expr_dunder_class: {message: "attribute access is not allowed in expressions", line: 6, col: 38}
expr_call_not_whitelisted: {message: "function 'open' is not allowed; allowed functions: sqrt", line: 6, col: 38}
expr_eval: {message: "function 'eval' is not allowed", line: 6, col: 38}
expr_lambda: {message: "only named functions can be called", line: 6, col: 38}
expr_huge_power: {message: "overflow in '10 ** 10 ** 10'", line: 6, col: 38}
division_by_zero: {message: "division by zero in '1 / 0'", line: 6, col: 38}
division_by_zero_parameter: {message: "division by zero in '1 / (L - 1)' ('L - 1' is 0); with L = 1", line: 4, col: 6}
python_tag: {message: "Python object tags are not allowed: '!!python/object/apply:os.system'", line: 6, col: 6}
custom_tag: {message: "unsupported tag '!units'", line: 6, col: 38}
merge_key: {message: "merge keys ('<<') are not supported", line: 7, col: 5}
recursive_alias: {message: "alias '*s' refers to a node that contains it", line: 8, col: 6}
billion_laughs: {message: "possible 'billion laughs' attack", line: 5, col: 45}   # line: log10 of the node limit
deep_nesting: {message: "nesting deeper than 50 levels", line: 1, col: 56}
disconnected: {message: "the structure is disconnected: node(s) c, d are not connected to node 'a'", line: 5, col: 3}
node_without_element: {message: "node 'lonely' is not connected to any element", line: 5, col: 3}
port_on_constrained_dof: {message: "port 'root': its actuator acts only on constrained DOFs", line: 10, col: 3}
port_on_absent_dof: {message: "port acts on ux at node 'b', which is not an active DOF", line: 10, col: 3}
port_on_unknown_node: {message: "unknown node 'tip' in port 'tip' actuator", line: 10, col: 26}
port_on_ball_joint_rotation: {message: "its actuator acts only along directions that no element resists", line: 10, col: 3}
buckling_above: {stage: analyze, message: "beam_column 'col': compression 3 puts the structure above buckling: 1 mode(s) with omega^2 < 0", line: 7, col: 22}
buckling_exact: {stage: analyze, message: ["puts the structure at buckling: 1 mode(s) at omega = 0", "compression 2.4674 (P = 2.4674011002723395"], line: 8, col: 72}
buckling_two_members: {stage: analyze, message: "beam_column 'c2': compression 30 puts the structure above buckling", line: 8, col: 71}
