# Regenerates the corpus files and MANIFEST.tsv / KNOWN_BUGS.tsv of this folder:
#   python3 make_corpus.py tests/reliability/corpus
# Files named fuzz_* are reproducers found by fuzz/run.sh, kept by hand (append
# their lines to KNOWN_BUGS.tsv or MANIFEST.tsv again after regenerating).
import json, os, sys
out = sys.argv[1]
os.makedirs(out, exist_ok=True)
man = []
def body(name="block", **kw):
    d = {"type": "body", "name": name, "mass": 1, "momentsofinertia": [1, 1, 1], "location": [0, 0, 1]}
    d.update(kw); return d
def slider(**kw):
    d = {"type": "rigid_point", "name": "slider", "body1": "block", "body2": "ground",
         "location": [0, 0, 1], "forces": 2, "moments": 3, "axis": [0, 0, 1]}
    d.update(kw); return d
def spring(**kw):
    d = {"type": "spring", "name": "spring", "body1": "block", "body2": "ground",
         "location1": [0, 0, 1], "location2": [0, 0, 0], "stiffness": 10, "damping": 0.1}
    d.update(kw); return d
def model(items, **kw):
    d = {"name": "corpus", "items": items}; d.update(kw); return d
def smd(*extra, **kw):
    return model([body(), slider(), spring()] + list(extra), **kw)
def raw(fname, text, status, msg, warn=""):
    mode = "wb" if isinstance(text, bytes) else "w"
    with open(os.path.join(out, fname), mode) as f: f.write(text)
    man.append((fname, status, msg, warn))
bugs = []
def bug(fname, obj, status, msg, warn=""):
    raw(fname, json.dumps(obj, indent=1), status, msg, warn)
    bugs.append(man.pop())
def js(fname, obj, status, msg, warn=""):
    raw(fname, json.dumps(obj, indent=1, allow_nan=True), status, msg, warn)

# ---- broken JSON
raw("empty.json", "", "EOM_ERR_PARSE", "empty.json|end of input")
raw("whitespace_only.json", "  \n\t \n", "EOM_ERR_PARSE", "end of input")
raw("truncated.json", '{"name": "x", "items": [ {"type": "body", "na', "EOM_ERR_PARSE", "malformed JSON")
raw("trailing_garbage.json", '{"items": []} }', "EOM_ERR_PARSE", "malformed JSON")
raw("trailing_comma.json", '{"items": [1, ],}', "EOM_ERR_PARSE", "malformed JSON")
raw("nul_byte.json", b'{"items": [\x00]}', "EOM_ERR_PARSE", "NUL byte")
raw("single_quotes.json", "{'items': []}", "EOM_ERR_PARSE", "malformed JSON|1:3")
raw("comment.json", '// a model\n{"items": []}', "EOM_ERR_PARSE", "malformed JSON|1:1")
raw("unterminated_string.json", '{"items": [], "name": "abc', "EOM_ERR_PARSE", "malformed JSON")
raw("utf8_bom.json", b'\xef\xbb\xbf' + json.dumps(smd()).encode(), "EOM_OK", "")
raw("bare_nan.json", '{"items": [{"type": "body", "name": "b", "mass": NaN}]}', "EOM_ERR_PARSE", "malformed JSON")
raw("bare_infinity.json", '{"items": [{"type": "body", "name": "b", "mass": Infinity}]}', "EOM_ERR_PARSE", "malformed JSON")
raw("bad_escape.json", '{"items": [], "name": "a\\qb"}', "EOM_ERR_PARSE", "malformed JSON")
raw("lone_surrogate.json", '{"items": [], "name": "\\ud800"}', "EOM_ERR_PARSE", "malformed JSON")
# ---- wrong types
raw("top_array.json", "[1, 2]", "EOM_ERR_TYPE", "JSON object")
raw("top_string.json", '"items"', "EOM_ERR_TYPE", "JSON object")
js("items_object.json", {"items": {}}, "EOM_ERR_TYPE", "'items'|array")
js("items_null.json", {"items": None}, "EOM_ERR_TYPE", "'items'")
js("item_number.json", {"items": [1]}, "EOM_ERR_TYPE", "item #0|object")
js("name_number.json", smd(name=5), "EOM_ERR_TYPE", "'name'|string")
js("item_name_number.json", model([body(name=7)]), "EOM_ERR_TYPE", "item #0|'name'")
js("type_number.json", model([{"type": 3, "name": "b"}]), "EOM_ERR_TYPE", "item 'b'|'type'")
js("mass_bool.json", model([body(mass=True), slider(), spring()]), "EOM_ERR_TYPE", "item 'block'|'mass'")
js("mass_array.json", model([body(mass=[1]), slider(), spring()]), "EOM_ERR_TYPE", "item 'block'|'mass'")
js("location_short.json", model([body(location=[0, 0]), slider(), spring()]), "EOM_ERR_TYPE", "item 'block'|'location'|got 2")
js("location_scalar.json", model([body(location=1), slider(), spring()]), "EOM_ERR_TYPE", "item 'block'|'location'")
js("location_nested.json", model([body(location=[0, [0], 1]), slider(), spring()]), "EOM_ERR_TYPE", "item 'block'|'location'|element 1")
js("body1_number.json", model([body(), slider(body1=3), spring()]), "EOM_ERR_TYPE", "item 'slider'|'body1'")
js("forces_fraction.json", model([body(), slider(forces=1.5), spring()]), "EOM_ERR_TYPE", "item 'slider'|'forces'|integer")
js("forces_huge.json", model([body(), slider(forces=1e10), spring()]), "EOM_ERR_TYPE", "item 'slider'|'forces'|integer")
js("parameters_array.json", smd(parameters=[1, 2]), "EOM_ERR_TYPE", "'parameters'")
js("parameter_bool.json", smd(parameters={"m": False}), "EOM_ERR_TYPE", "parameter 'm'")
js("stiffness_vec3_in_flex.json", model([body(), {"type": "flex_point", "name": "fp", "body1": "block", "body2": "ground",
   "location": [0, 0, 1], "forces": 3, "moments": 3, "stiffness": [1, 2, 3]}]), "EOM_ERR_TYPE", "item 'fp'|'stiffness'|got 3")
js("units_number.json", smd({"type": "sensor", "name": "z", "body1": "block", "body2": "ground",
   "location1": [0, 0, 1], "location2": [0, 0, 0], "units": 1}), "EOM_ERR_TYPE", "item 'z'|'units'")
# ---- missing fields
js("no_items.json", {"name": "x"}, "EOM_ERR_MISSING_FIELD", "'items'|missing")
js("item_no_type.json", model([{"name": "b", "mass": 1}]), "EOM_ERR_MISSING_FIELD", "item 'b'|'type'")
js("body_no_name.json", model([{"type": "body", "mass": 1}]), "EOM_ERR_MISSING_FIELD", "item #0|'name'")
js("spring_no_location2.json", model([body(), slider(), {"type": "spring", "name": "s", "body1": "block",
   "body2": "ground", "location1": [0, 0, 1], "stiffness": 1}]), "EOM_ERR_MISSING_FIELD", "item 's'|'location2'")
js("load_no_location.json", smd({"type": "load", "name": "push", "body": "block", "force": [0, 0, 1]}),
   "EOM_ERR_MISSING_FIELD", "item 'push'|'location'")
js("rigid_point_no_axis.json", model([body(), {"type": "rigid_point", "name": "rp", "body1": "block",
   "body2": "ground", "location": [0, 0, 1], "forces": 1, "moments": 3}]), "EOM_ERR_AXIS", "item 'rp'|'axis'")
js("weight_no_body.json", smd({"type": "weight", "name": "w", "g": 9.81}), "EOM_ERR_MISSING_FIELD", "item 'w'|'body'")
# ---- unknown names
js("unknown_type.json", smd({"type": "sprung", "name": "s2"}), "EOM_ERR_UNKNOWN_TYPE", "item 's2'|'sprung'")
js("unknown_body.json", model([body(), slider(body2="grund"), spring()]), "EOM_ERR_UNKNOWN_BODY", "item 'slider'|'body2'|grund")
js("unknown_load_frame.json", smd({"type": "load", "name": "push", "body": "block", "location": [0, 0, 1],
   "force": [0, 0, 1], "frame": "nowhere"}), "EOM_ERR_UNKNOWN_BODY", "item 'push'|'frame'|nowhere")
js("unknown_weight_body.json", smd({"type": "weight", "name": "w", "body": "blok"}), "EOM_ERR_UNKNOWN_BODY", "item 'w'|'body'|blok")
js("unknown_parameter.json", model([body(mass="mm"), slider(), spring()], parameters={"m": 1}), "EOM_ERR_UNKNOWN_PARAMETER", "item 'block'|'mass'|mm")
js("unknown_function.json", model([body(mass="sinh(1)"), slider(), spring()]), "EOM_ERR_EXPRESSION", "item 'block'|'mass'|sinh")
js("forward_parameter.json", smd(parameters={"a": "b*2", "b": 1}), "EOM_ERR_UNKNOWN_PARAMETER", "parameter 'a'|'b'|before")
js("self_parameter.json", smd(parameters={"a": "a+1"}), "EOM_ERR_UNKNOWN_PARAMETER", "parameter 'a'")
js("unknown_actuator.json", smd({"type": "sensor", "name": "z", "body1": "block", "body2": "ground",
   "location1": [0, 0, 1], "location2": [0, 0, 0], "actuator": "nope"}), "EOM_ERR_UNKNOWN_ACTUATOR", "item 'z'|'actuator'|nope")
js("strict_unknown_field.json", model([body(colour="red"), slider(), spring()]), "EOM_ERR_UNKNOWN_FIELD", "item 'block'|'colour'")
js("strict_unknown_top_key.json", smd(version=2), "EOM_ERR_UNKNOWN_FIELD", "'version'")
js("lenient_unknown_field.json", model([body(colour="red"), slider(), spring()]), "EOM_OK", "", "item 'block'|'colour'")
# ---- duplicates
raw("duplicate_top_key.json", '{"items": [], "items": []}', "EOM_ERR_DUPLICATE_NAME", "'items'|twice")
raw("duplicate_field.json", '{"items": [{"type": "body", "name": "b", "mass": 1, "mass": 2}]}', "EOM_ERR_DUPLICATE_NAME", "item 'b'|'mass'|twice")
raw("duplicate_parameter.json", '{"parameters": {"k": 1, "k": 2}, "items": []}', "EOM_ERR_DUPLICATE_NAME", "parameter 'k'")
js("parameter_pi.json", smd(parameters={"pi": 3}), "EOM_ERR_DUPLICATE_NAME", "'pi'")
js("duplicate_body.json", model([body(), body(), slider(), spring()]), "EOM_ERR_DUPLICATE_NAME", "block")
bug("duplicate_actuator.json", smd(*[{"type": "actuator", "name": "f", "body1": "block", "body2": "ground",
   "location1": [0, 0, 1], "location2": [0, 0, 0]}] * 2), "EOM_ERR_DUPLICATE_NAME", "'f'")
js("ground_redefined.json", model([body(name="ground"), slider(), spring()]), "EOM_ERR_GROUND_REDEFINED", "ground")
# ---- physically impossible
js("zero_length_spring.json", model([body(), slider(), spring(location2=[0, 0, 1])]), "EOM_ERR_ZERO_LENGTH", "item 'spring'")
js("zero_length_link.json", model([body(), slider(), spring(), {"type": "link", "name": "lk", "body1": "block",
   "body2": "ground", "location1": [1, 0, 1], "location2": [1, 0, 1]}]), "EOM_ERR_ZERO_LENGTH", "item 'lk'")
js("zero_length_beam.json", model([body(), {"type": "beam", "name": "bm", "body1": "block", "body2": "ground",
   "location1": [0, 0, 0], "location2": [0, 0, 0], "stiffness": 10}]), "EOM_ERR_ZERO_LENGTH", "item 'bm'")
js("zero_length_actuator.json", smd({"type": "actuator", "name": "f", "body1": "block", "body2": "ground",
   "location1": [0, 0, 1], "location2": [0, 0, 1]}), "EOM_ERR_ZERO_LENGTH", "item 'f'")
js("zero_axis.json", model([body(), slider(axis=[0, 0, 0]), spring()]), "EOM_ERR_AXIS", "item 'slider'|'axis'")
js("denormal_axis.json", model([body(), slider(axis=[0, 0, 1e-320]), spring()]), "EOM_ERR_AXIS", "item 'slider'|'axis'")
js("self_joined.json", model([body(), slider(body2="block"), spring()]), "EOM_ERR_SELF_JOINED", "item 'slider'")
js("forces_4.json", model([body(), slider(forces=4), spring()]), "EOM_ERR_COUNT", "item 'slider'|'forces'")
js("moments_negative.json", model([body(), slider(moments=-1), spring()]), "EOM_ERR_COUNT", "item 'slider'|'moments'")
js("negative_mass.json", model([body(mass=-1), slider(), spring()]), "EOM_ERR_INVALID_VALUE", "item 'block'|'mass'")
js("twist_2.json", model([body(), slider(), spring(twist=2)]), "EOM_ERR_INVALID_VALUE", "item 'spring'|'twist'")
js("sensor_order_4.json", smd({"type": "sensor", "name": "z", "body1": "block", "body2": "ground",
   "location1": [0, 0, 1], "location2": [0, 0, 0], "order": 4}), "EOM_ERR_INVALID_VALUE", "item 'z'|'order'")
js("sensor_local_position.json", smd({"type": "sensor", "name": "z", "body1": "block", "body2": "ground",
   "location1": [0, 0, 1], "location2": [0, 0, 0], "frame": 0}), "EOM_ERR_UNDEFINED_OUTPUT", "item 'z'|'frame'")
js("sensor_massless_acceleration.json", model([body(mass=0, momentsofinertia=[0, 0, 0]), slider(), spring(),
   {"type": "sensor", "name": "acc", "body1": "block", "body2": "ground",
    "location1": [0, 0, 1], "location2": [0, 0, 0], "order": 3}]), "EOM_ERR_UNDEFINED_OUTPUT", "item 'acc'|'order'")
tri = lambda **kw: dict({"type": "triangle_3", "name": "tri", "body1": "a", "body2": "b", "body3": "ground",
    "location1": [0, 0, 0], "location2": [1, 0, 0], "location3": [0, 1, 0], "modulus": 1e9, "thickness": 0.01}, **kw)
tb = [body("a", location=[0, 0, 0]), body("b", location=[1, 0, 0])]
js("triangle_collinear.json", model(tb + [tri(location3=[2, 0, 0])]), "EOM_ERR_DEGENERATE", "item 'tri'")
js("triangle_coincident.json", model(tb + [tri(location3=[1, 0, 0])]), "EOM_ERR_DEGENERATE", "item 'tri'")
js("triangle_5_collinear.json", model(tb + [tri(type="triangle_5", location3=[0.5, 0, 0])]), "EOM_ERR_DEGENERATE", "item 'tri'")
js("triangle_zero_modulus.json", model(tb + [tri(modulus=-1)]), "EOM_ERR_INVALID_VALUE", "item 'tri'|'modulus'")
js("off_axis_spin.json", model([body(momentsofinertia=[1, 2, 3], angular_velocity=[1, 1, 0]),
   {"type": "rigid_point", "name": "pin", "body1": "block", "body2": "ground", "location": [0, 0, 1],
    "forces": 3, "moments": 0}]), "EOM_ERR_OFF_AXIS_SPIN", "item 'block'|'angular_velocity'")
js("unbalanced_load.json", model([body(), slider(), {"type": "weight", "body": "block"}]),
   "EOM_ERR_NOT_EQUILIBRIUM", "equilibrium|body 'block'")
js("unbalanced_moment.json", model([body(), {"type": "rigid_point", "name": "hinge", "body1": "block",
   "body2": "ground", "location": [0, 0, 1], "forces": 3, "moments": 2, "axis": [0, 0, 1]},
   {"type": "load", "name": "torque", "body": "block", "location": [0, 0, 1], "moment": [0, 0, 5]}]),
   "EOM_ERR_NOT_EQUILIBRIUM", "equilibrium|body 'block'")
js("no_bodies.json", model([]), "EOM_ERR_EMPTY", "no bodies")
js("no_bodies_load_on_ground.json", model([{"type": "load", "name": "l", "body": "ground", "location": [0, 0, 0],
   "force": [1, 0, 0]}]), "EOM_ERR_EMPTY", "no bodies")
js("zero_dof_welded.json", model([body(), {"type": "rigid_point", "name": "weld", "body1": "block", "body2": "ground",
   "location": [0, 0, 1], "forces": 3, "moments": 3}, {"type": "weight", "body": "block"}]), "EOM_OK", "")
js("zero_dof_io.json", model([body(), {"type": "rigid_point", "name": "weld", "body1": "block", "body2": "ground",
   "location": [0, 0, 1], "forces": 3, "moments": 3},
   {"type": "actuator", "name": "f", "body1": "block", "body2": "ground", "location1": [0, 0, 1], "location2": [0, 0, 0]},
   {"type": "sensor", "name": "z", "body1": "block", "body2": "ground", "location1": [0, 0, 1], "location2": [0, 0, 0]}]),
   "EOM_OK", "")
js("overconstrained.json", model([body(), {"type": "rigid_point", "name": "weld", "body1": "block", "body2": "ground",
   "location": [0, 0, 1], "forces": 3, "moments": 3}, {"type": "rigid_point", "name": "weld2", "body1": "block",
   "body2": "ground", "location": [1, 0, 1], "forces": 3, "moments": 3}]), "EOM_OK", "", "weld")
js("massless_free.json", model([body(mass=0, momentsofinertia=[0, 0, 0]), slider(), spring(stiffness=0, damping=0)]), "EOM_OK", "")
js("free_body.json", model([body()]), "EOM_OK", "")
# ---- NaN / Inf
raw("overflow_mass.json", '{"items": [{"type": "body", "name": "b", "mass": 1e999}]}', "EOM_ERR_NOT_FINITE", "item 'b'|'mass'")
raw("overflow_negative.json", '{"items": [{"type": "body", "name": "b", "location": [0, -1e999, 0]}]}', "EOM_ERR_NOT_FINITE", "item 'b'|'location'|element 1")
js("expr_div_zero.json", model([body(location=[0, 0, "1/0"])]), "EOM_ERR_NOT_FINITE", "item 'block'|'location'|element 2|1/0")
js("expr_log_zero.json", model([body(mass="log(0)")]), "EOM_ERR_NOT_FINITE", "item 'block'|'mass'|log(0)")
js("expr_sqrt_negative.json", model([body(mass="sqrt(-1)")]), "EOM_ERR_NOT_FINITE", "item 'block'|'mass'|sqrt(-1)")
js("expr_zero_over_zero.json", model([body(), slider(), spring(stiffness="k/0")], parameters={"k": 0}), "EOM_ERR_NOT_FINITE", "item 'spring'|'stiffness'|k/0")
js("parameter_inf.json", smd(parameters={"k": "1/0"}), "EOM_ERR_NOT_FINITE", "parameter 'k'")
js("parameter_overflow.json", smd(parameters={"a": 1e300, "b": "a*a"}), "EOM_ERR_NOT_FINITE", "parameter 'b'")
js("expr_pow_overflow.json", model([body(), slider(), spring(stiffness="10^400")]), "EOM_ERR_NOT_FINITE", "item 'spring'|'stiffness'")
js("huge_force.json", smd({"type": "load", "name": "push", "body": "block", "location": [0, 0, 1], "force": [0, 0, 1e308]}), "EOM_OK", "")
js("huge_force_sideways.json", smd({"type": "load", "name": "push", "body": "block", "location": [0, 0, 1], "force": [1e308, 1e308, 0]}), "EOM_OK", "")
js("huge_stiffness.json", model([body(), slider(), spring(stiffness=1e308, damping=1e308)]), "EOM_OK", "")
js("huge_mass.json", model([body(mass=1e308, momentsofinertia=[1e308, 1e308, 1e308]), slider(), spring()]), "EOM_OK", "")
js("tiny_mass.json", model([body(mass=1e-300, momentsofinertia=[1e-300, 1e-300, 1e-300]), slider(), spring()]), "EOM_OK", "")
js("huge_location.json", model([body(location=[1e200, 0, 1]), slider(location=[1e200, 0, 1]), spring(location1=[1e200, 0, 1], location2=[1e200, 0, 0])]), "EOM_ERR_ZERO_LENGTH", "item 'spring'|'location2'")
# the slider holds x, y and every rotation: the reference motion breaks it
# (until finding 14 the violation and its scale both overflowed to inf)
js("huge_velocity.json", model([body(velocity=[1e300, 0, 0], angular_velocity=[0, 0, 1e300]), slider(), spring()]), "EOM_ERR_INVALID_VALUE", "item 'slider'|violates this constraint")
# ---- expressions
js("expr_trailing_operator.json", model([body(mass="2*")]), "EOM_ERR_EXPRESSION", "item 'block'|'mass'|2*")
js("expr_unbalanced.json", model([body(mass="(1+2")]), "EOM_ERR_EXPRESSION", "item 'block'|'mass'")
js("expr_empty.json", model([body(mass="")]), "EOM_ERR_EXPRESSION", "item 'block'|'mass'|empty")
js("expr_deep.json", model([body(mass="(" * 100000 + "1" + ")" * 100000)]), "EOM_ERR_EXPRESSION", "item 'block'|'mass'")
js("expr_inf_literal.json", model([body(mass="inf")]), "EOM_ERR_UNKNOWN_PARAMETER", "item 'block'|'mass'|inf")
js("expr_hex.json", model([body(mass="0x10")]), "EOM_ERR_EXPRESSION", "item 'block'|'mass'")
js("expr_atan2_one_arg.json", model([body(mass="atan2(1)")]), "EOM_ERR_EXPRESSION", "item 'block'|'mass'|atan2")
bug("huge_weight.json", model([body(mass=1e308), slider(), spring(), {"type": "weight", "name": "w", "body": "block", "g": 1e300}]), "EOM_ERR_NOT_FINITE", "item 'w'")
bug("huge_force_moment.json", smd({"type": "load", "name": "push", "body": "block", "location": [0, 1e300, 1], "force": [0, 0, 1e300]}), "EOM_ERR_NOT_FINITE", "item 'push'")
js("expr_nested_300.json", model([body(mass="(" * 300 + "1" + ")" * 300)]), "EOM_ERR_EXPRESSION", "item 'block'|'mass'|nested")
js("sensor_zero_length.json", smd({"type": "sensor", "name": "z", "body1": "block", "body2": "ground",
   "location1": [0, 0, 1], "location2": [0, 0, 1]}), "EOM_ERR_ZERO_LENGTH", "item 'z'|'location2'")
bug("inertia_impossible.json", model([body(momentsofinertia=[1, 1, 5]), slider(), spring()]), "EOM_ERR_INVALID_VALUE", "item 'block'|'momentsofinertia'")
bug("inertia_negative.json", model([body(momentsofinertia=[-1, 1, 1]), slider(), spring()]), "EOM_ERR_INVALID_VALUE", "item 'block'|'momentsofinertia'")
man.append(("missing_file.json", "EOM_ERR_IO", "missing_file.json|cannot open", ""))
man.append((".", "EOM_ERR_IO", "cannot read", ""))
# ---- odd bytes and names
raw("non_utf8_name.json", b'{"name": "\xff\xfe", "items": [{"type": "body", "name": "b\xc3\x28", "mass": 1}, '
    b'{"type": "spring", "body1": "b\xc3\x28x", "body2": "ground", "location1": [0,0,0], "location2": [0,0,1]}]}',
    "EOM_ERR_UNKNOWN_BODY", "item #1|'body1'")
js("empty_body_name.json", model([body(name=""), slider(body1=""), spring(body1="")]), "EOM_ERR_MISSING_FIELD", "item #0|'name'")
js("control_chars_name.json", model([body(name="a\u0001\nb"), slider(body1="a\u0001\nb"), spring(body1="a\u0001\nb")]), "EOM_OK", "")
with open(os.path.join(out, "MANIFEST.tsv"), "w") as f:
    f.write("# The bad-input corpus: file, expected status (after load, build, linearise and\n"
            "# analyse: the first that fails), substrings the message must contain (| between\n"
            "# them, empty for none), substrings some warning must contain.  Files named\n"
            "# strict_* are loaded with EOM_JSON_STRICT (the default), lenient_* with EOM_JSON_LENIENT.  gen:* are generated by the test.\n")
    for r in man:
        f.write("\t".join(r) + "\n")
with open(os.path.join(out, "KNOWN_BUGS.tsv"), "w") as f:
    f.write("# Library bugs outside src/json (the same columns as MANIFEST.tsv): each line\n"
            "# fails until the core is fixed; then move it to MANIFEST.tsv.\n")
    for r in bugs:
        f.write("\t".join(r) + "\n")
print(len(man), len(bugs))
