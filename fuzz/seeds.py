#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (fuzz/corpus/TARGET/) from the
repository's graphs, robots and bad inputs, and from the hand-written seeds
below. Run from the repository's root; existing corpus files are kept (the
fuzzers add theirs, and `cargo fuzz cmin` shrinks the set)."""
import hashlib
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent
CORPUS = ROOT / "fuzz" / "corpus"
SEP = b"\n%%\n"


def put(target, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    name = "seed-" + hashlib.sha1(data).hexdigest()[:16]
    (d / name).write_bytes(data)


def files(*patterns):
    for p in patterns:
        yield from sorted(ROOT.glob(p))


# load_run: every graph and every bad input
for f in files("graphs/*.ron", "graphs/*/*.ron", "tests/engine/graphs/**/*.ron",
               "tests/bad_inputs/cases/*.ron", "tests/bad_inputs/subsystems/*.ron"):
    put("load_run", f.read_bytes())

# urdf: the shipped robots and the hand-made bad ones
for f in files("robots/*.urdf", "tests/**/*.urdf"):
    put("urdf", f.read_bytes())

# subsystems: a top file, up to two subsystem files and a robot, with their
# references renamed to the scratch folder's names
def tree(top, subs, urdf=None):
    texts = [top.read_text()] + [s.read_text() for s in subs]
    for i, sub in enumerate(subs):
        name = ["a.ron", "b.ron"][i]
        pattern = r'file: "[^"]*' + re.escape(sub.name) + '"'
        texts = [re.sub(pattern, f'file: "{name}"', t) for t in texts]
    text = texts[0]
    parts = [t.encode() for t in texts[1:]] + [b""] * (3 - len(subs))
    if urdf is not None:
        for i in range(2):
            parts[i] = re.sub(rb'file: "[^"]*\.urdf"', b'file: "robot.urdf"', parts[i])
        text = re.sub(r'file: "[^"]*\.urdf"', 'file: "robot.urdf"', text)
        parts[2] = urdf.read_bytes()
    put("subsystems", SEP.join([text.encode()] + parts))


g = ROOT / "graphs"
sub = ROOT / "tests/engine/graphs/subsystems"
bad = ROOT / "tests/bad_inputs"
ctl = g / "controllers"
tree(g / "continuous_fig13.ron", [ctl / "fpiac_springs_affine.ron"])
tree(g / "continuous_fig05.ron", [ctl / "fpiac_arm_corrupted.ron"])
tree(g / "demo_two_plants.ron", [ctl / "fpiac_springs_affine.ron"])
tree(sub / "fig13_twice.ron", [ctl / "fpiac_springs_affine.ron"])
tree(sub / "fig26_composed.ron", [ctl / "fpiac_springs_complex.ron"])
tree(sub / "nest_top.ron", [sub / "nest_mid.ron", sub / "nest_leaf.ron"])
tree(sub / "urdf/top.ron", [sub / "urdf/ctl/model.ron"], sub / "urdf/ctl/robots/two_link.urdf")
tree(g / "ur5_fpiac.ron", [], ROOT / "robots/ur5.urdf")
for case in ["subsystem_algebraic_loop", "subsystem_bad_set", "subsystem_unconnected_input",
             "subsystem_unknown_input_port", "subsystem_unknown_port", "subsystem_set_entry_line"]:
    tree(bad / f"cases/{case}.ron", [bad / "subsystems/pass.ron"])
tree(bad / "cases/subsystem_include_cycle.ron", [bad / "subsystems/cycle_a.ron", bad / "subsystems/cycle_b.ron"])
tree(bad / "cases/subsystem_inner_misspelt.ron", [bad / "subsystems/outer_of_misspelt.ron", bad / "subsystems/misspelt.ron"])
tree(bad / "cases/subsystem_inner_value.ron", [bad / "subsystems/bad_value.ron"])
# a subsystem file alone, as the top file
put("subsystems", (ctl / "fpiac_springs_affine.ron").read_bytes())
put("subsystems", b'(name: "cycle", blocks: {"s": {"Subsystem": (file: "top.ron")}}, wires: [])')

# overrides: first byte picks the graph (fuzz/entries/overrides.rs GRAPHS)
OVERRIDES = [
    (0, "set desired.a=5.0"),
    (0, "set desired.a=5.0\nset deformation.lambda_a=0.5\nduration 0.5"),
    (0, "grid desired.a=1:2:3"),
    (0, "grid desired.a=[1.0, 2.0]\ngrid deformation.lambda_a=0.1:0.9:5"),
    (0, "grid gain=[0.5, 2.0]\nset deformation.lambda_a={gain}"),
    (0, "set rates.deformation=2"),
    (0, "set desired.a=nan"),
    (0, "set deformation.lambda_aa=0.5"),
    (0, "dt 0.002\nduration 1"),
    (0, "dt -1"),
    (1, "set plant.model.m2=2.0\nset model.model.m3=1.5"),
    (1, "grid kinematic.poles=[[4.0, 4.0, 4.0], [8.0, 8.0, 8.0]]"),
    (2, "set controller.deformation.lambda_a=0.5"),
    (2, "set controller.desired.a=[1.0]"),
    (3, "set pid.kp=[2.0]\nset pid.ki=[0.5]"),
    (4, "set plant.model.mass_scale=2.0"),
    (4, "set plant.model.links={\"wrist_3_link\": (mass: 0.5)}"),
    (4, "set plant.model.mass_scale=-1"),
    (5, "grid x=0:1:3\nset gain_f.k={x}"),
]
for pick, text in OVERRIDES:
    put("overrides", bytes([pick]) + text.encode())

# expression: inputs, parameters, formula
EXPRESSIONS = [
    "e, ym\ngamma=0.5\n-gamma * e * ym",
    "x\n\nsin(x)^2 + cos(x)^2",
    "x, y\na=2, b=3\natan2(y, x) * a - b",
    "u\n\nsqrt(-1)",
    "u\n\nln(0)",
    "u\nk=1\nmin(u, k) + max(u, -k) + sign(u) + floor(u) + ceil(u)",
    "a\n\n-a^2^3",
    "x\n\n((((x))))",
    "x\n\nexp(1e3)",
    "x\n\n1 / (x - x)",
    "x\n\nsin(x, x)",
    "x\n\nfoo(x)",
    "pi\n\npi",
    "x\n\nx +",
    "\nk=3\nk * pi",
    "x, x\n\nx",
    "x\n\ntanh(x) + asin(0.5) + acos(0.5) + atan(1) + sinh(1) + cosh(1) + abs(-x) + tan(x)",
]
for text in EXPRESSIONS:
    put("expression", text.encode())


# dictionaries: the names the inputs are made of, read off the seeds
def dictionary(name, words):
    def quote(w):
        return '"' + w.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\x0A") + '"'
    lines = sorted({quote(w) for w in words if w})
    (ROOT / "fuzz" / f"{name}.dict").write_text("\n".join(lines) + "\n")


ron = [f.read_text(errors="replace") for f in files("graphs/*.ron", "graphs/*/*.ron", "tests/engine/graphs/**/*.ron",
                                    "tests/bad_inputs/cases/*.ron")]
ron_words = set()
for t in ron:
    ron_words |= {m + ":" for m in re.findall(r"\b([a-z_][a-z0-9_]*)\s*:", t)}
    ron_words |= {'{"' + m + '":' for m in re.findall(r'\{"([A-Z][A-Za-z0-9]*)"\s*:', t)}
    ron_words |= set(re.findall(r"\b([A-Z][A-Za-z0-9]*)\b", t))
ron_words |= {"(", ")", "[", "]", "{", "}", "1e308", "-0.0", "NaN", "inf", "0.001"}
dictionary("load_run", ron_words)
dictionary("subsystems", ron_words | {"\n%%\n", 'file: "a.ron"', 'file: "b.ron"', 'file: "top.ron"',
                                      'file: "robot.urdf"', '{"Subsystem": (file: "a.ron")}',
                                      "inputs:", "outputs:", "set:", "rates:"})
urdf_words = set()
for f in files("robots/*.urdf", "tests/**/*.urdf"):
    t = f.read_text(errors="replace")
    urdf_words |= {"<" + m for m in re.findall(r"<([a-z_]+)", t)}
    urdf_words |= {m + "=" for m in re.findall(r"\b([a-z_]+)=\"", t)}
urdf_words |= {"/>", "</link>", "</joint>", "</robot>", '"0 0 1"', '"nan"', '"inf"', '"-1"', '"1e300"',
               'type="revolute"', 'type="continuous"', 'type="prismatic"', 'type="fixed"'}
dictionary("urdf", urdf_words)
dictionary("overrides", {"set ", "grid ", "dt ", "duration ", "\n", "=", ":", "[", "]", "{", "}",
                         "desired.a", "deformation.lambda_a", "rates.", "model.", "plant.model.",
                         "mass_scale", "links", "controller.", "kinematic_q1.poles", "pid.kp",
                         "gain_f.k", "1e308", "nan", "-1", "0:1:3", "1:2:1000000000"} | ron_words)
dictionary("expression", {"sin(", "cos(", "tan(", "asin(", "acos(", "atan(", "atan2(", "sinh(",
                          "cosh(", "tanh(", "exp(", "ln(", "sqrt(", "abs(", "sign(", "min(",
                          "max(", "floor(", "ceil(", "pi", "^", "*", "/", "+", "-", ",", "(",
                          ")", "\n", "1e308", "1e-3", "x", "y", "e", "gamma="})
