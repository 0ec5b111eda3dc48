"""kytoon from Python: the dynamics of a tethered balloon (docs/python.md).

The functions run what the kytoon commands compute and return plain Python data: NumPy
float64 arrays under the column names of the commands' CSV tables, lists of str for their
text columns, and dicts for their JSON documents (docs/outputs.md gives every name and unit).

    import kytoon
    s = kytoon.load("scenarios/lrc-reference.toml")
    r = kytoon.sweep(s.with_parameters(CLC=90), axis="longitudinal")
    r["longitudinal"]["critical"]["V"]          # critical speeds, m/s
    r["longitudinal"]["roots"]["re"]            # growth rates, 1/s

Functions: load, load_all, scenario, sweep, linearize, simulate, crosscheck, dynalist.
Errors: Error, and its subclasses InputError (bad input: file, line, key, detail) and
NumericalError (a computation that did not succeed). The long computations release the GIL:
other Python threads run meanwhile, and several computations may run in threads at once.
"""

import math as _math
import numbers as _numbers
import os as _os
import re as _re
import json as _json

__all__ = [
    "Error", "InputError", "NumericalError", "Scenario", "load", "load_all", "scenario",
    "sweep", "linearize", "simulate", "crosscheck", "dynalist",
]


class Error(Exception):
    """A failure kytoon reports: the message says what went wrong and where."""


class InputError(Error):
    """Bad input: a scenario, deck, dict or argument that cannot be used.

    Attributes: ``file`` (the file, "dict" for a scenario built from a dict, "argument" for a
    function's argument), ``line`` (0 when unknown), ``key`` (the scenario key, NAMELIST
    variable or argument name) and ``detail`` (what was expected). ``str(e)`` is the message
    the command line prints.
    """

    def __init__(self, message, file="", line=0, key="", detail=""):
        # The commands' messages name their options; here they are the functions' arguments.
        spoken = _re.sub(r"--([a-z][a-z-]*)(?: ([A-Z][A-Z_0-9]*)\b)?",
                         lambda m: m.group(1).replace("-", "_") + ("=" + m.group(2) if m.group(2)
                                                                   else ""), detail)
        if message.endswith(detail):
            message = message[:len(message) - len(detail)] + spoken
        detail = spoken
        if file == "command line":  # an option of the command: the function's argument
            key = key.lstrip("-").replace("-", "_")
            file, message = "argument", f"argument {key}: {detail}"
        elif file == "--set":
            file, message = "set", f"set: {key}: {detail}"
        super().__init__(message)
        self.file, self.line, self.key, self.detail = file, line, key, detail


class NumericalError(Error):
    """A computation that did not succeed on valid input (no convergence, a singular matrix,
    a result that is not finite); the message says what failed and where."""


from . import _kytoon  # noqa: E402  (the error classes above are raised by it)

# Top-level keys of a scenario file (docs/scenario.md); any other key of a dict given to
# scenario() is taken as a NAMELIST variable.
_SCENARIO_KEYS = {"title", "axes", "speeds", "parameters", "options", "aero", "simulation",
                  "hull", "case"}


class Scenario:
    """One case of a scenario file or card deck, as the kytoon commands read it.

    Attributes: ``title``, ``source`` (the file, or "dict"), ``line`` (where the case starts),
    ``number`` (its number among the input's ``cases``), ``axes`` (list of "longitudinal",
    "lateral"), ``speeds`` (the wind speeds of its sweep, m/s, float64 array), ``parameters``
    (every NAMELIST variable: {NAME: {"value", "unit", "given"}}, in the report's units, as
    summary.json's inputs.parameters), ``overrides`` (the NAME=VALUE overrides given with
    with_parameters) and ``toml`` (the scenario text of one built from a dict).
    """

    def __init__(self, core):
        self._core = core

    title = property(lambda self: self._core.title)
    source = property(lambda self: self._core.source)
    line = property(lambda self: self._core.line)
    number = property(lambda self: self._core.number)
    cases = property(lambda self: self._core.cases)
    axes = property(lambda self: self._core.axes)
    speeds = property(lambda self: self._core.speeds)
    parameters = property(lambda self: self._core.parameters)
    overrides = property(lambda self: list(self._core.sets))
    toml = property(lambda self: self._core.text)

    def with_parameters(self, **values):
        """A copy with NAMELIST variables set, e.g. ``s.with_parameters(CLC=90, SHR=0.4)``.

        Each value is checked as the commands' ``--set NAME=VALUE`` checks it (a known name, a
        value in range: InputError otherwise); the sweep, simulation or cross-check refuses a
        variable its model does not read, as the command does.
        """
        return Scenario(_kytoon._with_sets(self._core, _assignments(values, "with_parameters")))

    set = with_parameters

    def __repr__(self):
        return (f"kytoon.Scenario({self.title!r}, source={self.source!r}, case {self.number} of "
                f"{self.cases}, axes={self.axes}, {len(self.speeds)} speeds"
                + (f", overrides={self.overrides}" if self.overrides else "") + ")")


def _number_text(name, value, where):
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise TypeError(f"{where}: {name} must be a number, got {type(value).__name__}")
    x = float(value)
    if not _math.isfinite(x):
        raise ValueError(f"{where}: {name} must be finite, got {x}")
    return repr(x) if not float(x).is_integer() or abs(x) >= 1e16 else str(int(x))


def _assignments(values, where):
    """{NAME: value} or [(NAME, value)] as the commands' NAME=VALUE overrides."""
    if values is None:
        return []
    if isinstance(values, dict):
        items = values.items()
    else:
        try:
            items = [(k, v) for k, v in values]
        except (TypeError, ValueError):
            raise TypeError(f"{where}: expected a dict {{NAME: value}}, got "
                            f"{type(values).__name__}") from None
    out = []
    for k, v in items:
        if not isinstance(k, str):
            raise TypeError(f"{where}: a variable's name must be a str, got {type(k).__name__}")
        out.append(f"{k}={_number_text(k, v, where)}")
    return out


def _cases(core):
    return [Scenario(c) for c in core]


def _choice(case):
    if case is None:
        return None
    if isinstance(case, bool) or not isinstance(case, (int, str)):
        raise TypeError(f"case: expected a case number or title, got {type(case).__name__}")
    return str(case)


def _path(path, what="path"):
    if not isinstance(path, (str, _os.PathLike)):
        raise TypeError(f"{what}: expected a file name (str or os.PathLike), got "
                        f"{type(path).__name__}")
    return _os.fspath(path)


def load(path, case=None):
    """Read one case of a scenario (.toml) or card deck, as ``kytoon sweep`` reads it.

    ``case`` chooses it as the commands' ``--case`` does: its number (1, 2, ...) or title;
    by default the first. Returns a Scenario. Raises InputError (naming file, line and key)
    for a file that cannot be read or parsed.
    """
    if isinstance(case, str) and case.strip().lower() == "all":
        raise ValueError("case: load() reads one case; load_all(path) reads every case")
    return _cases(_kytoon._load(_path(path), _choice(case)))[0]


def load_all(path):
    """Every case of a scenario (.toml) or card deck, as a list of Scenario."""
    return _cases(_kytoon._load(_path(path), "all"))


def _toml_value(v, where):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return _json.dumps(v)  # a TOML basic string: JSON's escapes are TOML's
    if isinstance(v, _numbers.Real):
        x = float(v)
        if not _math.isfinite(x):
            raise ValueError(f"scenario: {where} must be finite, got {x}")
        return str(int(v)) if isinstance(v, _numbers.Integral) else repr(x)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x, where) for x in v) + "]"
    if hasattr(v, "tolist"):  # a NumPy array or scalar
        return _toml_value(v.tolist(), where)
    raise TypeError(f"scenario: {where}: expected a number, str, bool or list, got "
                    f"{type(v).__name__}")


def _toml_key(k):
    """A TOML key: bare when it can be, else quoted."""
    return k if k and all(c.isascii() and (c.isalnum() or c in "_-") for c in k) else _json.dumps(k)


def _toml_table(d, prefix, lines):
    """The keys of `d` under [prefix], sub-dicts as their own tables."""
    tables = []
    for k, v in d.items():
        if not isinstance(k, str):
            raise TypeError(f"scenario: a key must be a str, got {type(k).__name__}")
        name = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            tables.append((name, v))
        elif k == "case" and not prefix:
            continue
        else:
            lines.append(f"{_toml_key(k)} = {_toml_value(v, name)}")
    for name, v in tables:
        lines.append("")
        lines.append("[" + ".".join(_toml_key(p) for p in name.split(".")) + "]")
        _toml_table(v, name, lines)


def _toml(d):
    if not isinstance(d, dict):
        raise TypeError(f"scenario: expected a dict, got {type(d).__name__}")
    top = {}
    parameters = dict(d.get("parameters", {}))
    for k, v in d.items():
        if k in _SCENARIO_KEYS:
            if k != "parameters":
                top[k] = v
        else:
            parameters[k] = v  # the shorthand: a NAMELIST variable at the top level
    if parameters:
        top["parameters"] = parameters
    lines = []
    _toml_table({k: v for k, v in top.items() if k != "case"}, "", lines)
    cases = top.get("case", [])
    if isinstance(cases, dict):
        cases = [cases]
    for c in cases:
        if not isinstance(c, dict):
            raise TypeError(f"scenario: each case must be a dict, got {type(c).__name__}")
        lines.append("")
        lines.append("[[case]]")
        _toml_table(c, "", lines)
        # A [[case]]'s sub-tables are [case.X] in TOML.
        for i in range(len(lines) - 1, -1, -1):
            if lines[i] == "[[case]]":
                break
            if lines[i].startswith("[") and not lines[i].startswith("[[case"):
                lines[i] = "[case." + lines[i][1:]
    return "\n".join(lines) + "\n"


def scenario(spec, case=None):
    """A Scenario from a dict with a scenario file's structure (docs/scenario.md)::

        kytoon.scenario({"title": "stiffer tether", "axes": ["longitudinal"],
                         "speeds": {"vmin": 5, "delv": 5, "nvel": 8},   # or {"list": [...]}
                         "parameters": {"CLC": 90}, "options": {...}, "aero": {...},
                         "simulation": {...}, "case": [{...}, ...]})

    Report variables may also be given at the top level: ``kytoon.scenario({"CLC": 90})``.
    Keys not given keep the report's values. The dict is written as TOML (its text:
    ``Scenario.toml``) and read by the scenario reader, so every check and message is the
    file's (file "dict", the line of that text, the key). ``case`` chooses among [[case]]
    variants as in load().
    """
    if isinstance(case, str) and case.strip().lower() == "all":
        raise ValueError("case: scenario() builds one case; choose it by number or title")
    text = _toml(spec)
    return _cases(_kytoon._read_text(text, "dict", _choice(case)))[0]


def _scenario_of(s, where):
    if isinstance(s, Scenario):
        return s
    if isinstance(s, (str, _os.PathLike)):
        return load(s)
    if isinstance(s, dict):
        return scenario(s)
    raise TypeError(f"{where}: expected a Scenario, a file name or a dict, got "
                    f"{type(s).__name__}")


def _one_of(name, value, choices, optional=False):
    if value is None and optional:
        return None
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name}: expected one of {', '.join(map(repr, choices))}, got "
                         f"{value!r}")
    return value


def _int(name, value, optional=False, lo=-2**31, hi=2**31 - 1):
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        raise TypeError(f"{name}: expected an int, got {type(value).__name__}")
    if not lo <= int(value) <= hi:
        raise ValueError(f"{name}: expected a whole number in {lo} .. {hi}, got {value}")
    return int(value)


def _real(name, value):
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise TypeError(f"{name}: expected a number, got {type(value).__name__}")
    return float(value)


_AXES = ("longitudinal", "lateral", "both")


def sweep(scenario, axis=None, model="report", set=None, tether=None, added_mass=None,
          nodes=None, aero_axes=None):
    """The linear stability sweep over the wind speeds, as ``kytoon sweep`` computes it.

    scenario: a Scenario, a file name (loaded with load()) or a dict (scenario()).
    axis: "longitudinal", "lateral" or "both" of the axes the input has data for (default:
        the input's axes).
    model: "report" (the 1973 equations) or "linearized" (the nonlinear model linearized
        about its static equilibrium at each speed, ``--model linearized``), with its
        settings tether ("quasi-static" | "dynamic"), added_mass ("report" | "body"),
        nodes (tether segments, 2 .. 200) and aero_axes ("stability" | "wind").
    set: {NAME: value} overrides of NAMELIST variables (as ``--set``; after the scenario's
        own with_parameters).

    Returns {axis: tables} for each axis swept; tables maps each CSV table of the axis's
    result folder to its columns (docs/outputs.md, "kytoon sweep"): "roots", "modes",
    "tether", "critical", "events", "margins", "mode_table" and, for the 1973 model,
    "aero", "springs", "uncoupled"; numeric columns are float64 arrays (an empty cell NaN),
    text columns lists of str. tables["summary"] is the axis's summary.json as a dict.
    Nothing is left on disk.
    """
    s = _scenario_of(scenario, "sweep")
    axis = _one_of("axis", axis, _AXES, optional=True)
    model = _one_of("model", model, ("report", "linearized"))
    sets = _assignments(set, "set")
    if model == "report":
        given = [n for n, v in (("tether", tether), ("added_mass", added_mass),
                                ("nodes", nodes), ("aero_axes", aero_axes)) if v is not None]
        if given:
            raise ValueError(f"{given[0]}: a setting of the nonlinear model: give it with "
                             "model='linearized' (the 1973 model has Neumark's cable and the "
                             "report's added masses)")
        return _kytoon._sweep_report(s._core, axis, sets)
    return _kytoon._sweep_linearized(
        s._core, axis, sets, _one_of("tether", tether, ("quasi-static", "dynamic"), True),
        _one_of("added_mass", added_mass, ("report", "body"), True), _int("nodes", nodes, True),
        _one_of("aero_axes", aero_axes, ("stability", "wind"), True))


def linearize(scenario, speed, axis=None, tether="quasi-static", nodes=40,
              added_mass="report", aero_axes=None, set=None):
    """The nonlinear model's linearization at its static equilibrium at ``speed`` (m/s), as
    ``kytoon linearize`` computes it.

    axis: the linear module's axes the eigenvalues are matched to (default: the input's);
    tether ("quasi-static" | "dynamic"), nodes (segments, 2 .. 200), added_mass ("report" |
    "body"), aero_axes ("stability" | "wind"; default: the scenario's), set: {NAME: value}.

    Returns a dict: "state_matrix" (2-D float64, rows and columns as "states"), "states"
    (x, y, z, phi, theta, psi, their _dot, tether_0 ...), "eigenvalues" (complex array),
    "eigenvectors" (complex 2-D, column k for eigenvalue k, rows as the states), "table"
    (eigenvalues.csv's columns: index, re, im, axis, mode, name, report_re, report_im, mac,
    weak_mac, x_re, x_im, ... psi_im; an unmatched eigenvalue's cells NaN or "") and
    "document" (linearization.json as a dict: equilibrium, matches, scaled vectors).
    """
    s = _scenario_of(scenario, "linearize")
    out = _kytoon._linearize(
        s._core, _real("speed", speed), _one_of("axis", axis, _AXES, True),
        _one_of("tether", tether, ("quasi-static", "dynamic")), _int("nodes", nodes),
        _one_of("added_mass", added_mass, ("report", "body")),
        _one_of("aero_axes", aero_axes, ("stability", "wind"), True) or "",
        _assignments(set, "set"))
    out["table"] = _eigenvalue_table(out["document"])
    return out


def _eigenvalue_table(doc):
    import numpy as np
    nan = float("nan")
    rows = doc["eigenvalues"]
    t = {"index": np.array([r["index"] for r in rows], dtype=float),
         "re": np.array([r["lambda"]["re"] for r in rows]),
         "im": np.array([r["lambda"]["im"] for r in rows]),
         "axis": [r["axis"] for r in rows],
         "mode": [r.get("mode", "") for r in rows],
         "name": [r.get("name", "") for r in rows],
         "report_re": np.array([r["report"]["re"] if "report" in r else nan for r in rows]),
         "report_im": np.array([r["report"]["im"] if "report" in r else nan for r in rows]),
         "mac": np.array([r.get("mac", nan) for r in rows]),
         "weak_mac": [("true" if r["weak_mac"] else "false") if "weak_mac" in r else ""
                      for r in rows]}
    for q in ("x", "y", "z", "phi", "theta", "psi"):
        t[q + "_re"] = np.array([r["vector"][q]["re"] for r in rows])
        t[q + "_im"] = np.array([r["vector"][q]["im"] for r in rows])
    return t


# simulate()'s keyword settings: their kind and the command-line option each stands for.
_SIM_NUMBERS = ("speed", "duration", "output_interval", "tether_interval", "rtol", "atol", "ea",
                "axial_damping", "pitch", "yaw", "roll", "gust", "intensity",
                "profile_exponent", "roughness", "reference_height", "gust_u", "gust_v",
                "gust_w", "gust_start", "gust_duration", "gust_frequency")
_SIM_CHOICES = {"tether": ("quasi-static", "dynamic"), "added_mass": ("report", "body"),
                "aero_axes": ("stability", "wind"),
                "jacobian": ("automatic", "difference-quotient"),
                "turbulence": ("light", "moderate", "severe"),
                "spectrum": ("dryden", "von-karman", "kaimal"),
                "profile": ("uniform", "power-law", "log-law"),
                "gust_shape": ("step", "1-cosine", "sine")}
_SIM_FLAGS = ("munk_moment", "rates_at_reference_point", "gust_uniform")


def simulate(scenario, speed=None, duration=None, set=None, **settings):
    """A time-domain run of the nonlinear model, as ``kytoon simulate`` computes it.

    speed (m/s) and duration (s): as --speed and --duration (or the scenario's [simulation]
    table). Further keyword settings, each as the command's option of that name (a setting
    not given keeps the scenario's [simulation] value, else the default; docs/simulation.md):
    tether ("quasi-static" | "dynamic"), nodes, added_mass, pitch, yaw, roll (deg), offset
    ([dx, dy, dz], m), gust (m/s), output_interval, tether_interval (s), rtol, atol, ea,
    axial_damping, hull_contact (False: --no-hull-contact), munk_moment,
    rates_at_reference_point (True: the flag), aero_axes, jacobian, and the wind: turbulence,
    intensity, spectrum, seed, profile, profile_exponent, roughness, reference_height,
    gust_shape, gust_u, gust_v, gust_w, gust_start, gust_duration, gust_frequency,
    gust_uniform. set: {NAME: value} overrides of NAMELIST variables.

    Returns a dict: "trajectory" (trajectory.csv's columns as float64 arrays: t, x, y, z,
    roll_deg, pitch_deg, yaw_deg, p, q, r, airspeed, alpha_deg, beta_deg, tension_top,
    tension_winch, contact_force, u, v, w), "tether" (tether.csv's: t, node, x, y, z at the
    tether interval), "response" (summary.json's response: mean, min, max, peak and RMS of
    pitch, yaw, roll and both tensions, and the final state) and "summary" (summary.json).
    """
    s = _scenario_of(scenario, "simulate")
    options = {}
    if speed is not None:
        options["speed"] = _real("speed", speed)
    if duration is not None:
        options["duration"] = _real("duration", duration)
    for k, v in settings.items():
        if v is None:
            continue
        if k in _SIM_NUMBERS:
            options[k] = _real(k, v)
        elif k in _SIM_CHOICES:
            options[k] = _one_of(k, v, _SIM_CHOICES[k])
        elif k == "nodes":
            options[k] = _int(k, v)
        elif k == "seed":
            options[k] = _int(k, v, lo=0, hi=2**64 - 1)
        elif k == "offset":
            try:
                offset = [_real("offset", x) for x in v]
            except TypeError:
                raise TypeError("offset: expected [dx, dy, dz] in m") from None
            if len(offset) != 3:
                raise ValueError(f"offset: expected 3 values [dx, dy, dz], got {len(offset)}")
            options[k] = offset
        elif k == "hull_contact":
            if not isinstance(v, bool):
                raise TypeError(f"hull_contact: expected a bool, got {type(v).__name__}")
            if not v:
                options["no_hull_contact"] = True
        elif k in _SIM_FLAGS:
            if not isinstance(v, bool):
                raise TypeError(f"{k}: expected a bool, got {type(v).__name__}")
            if v:
                options[k] = True
        else:
            raise TypeError(f"simulate() got an unexpected keyword argument {k!r}")
    return _kytoon._simulate(s._core, options, _assignments(set, "set"))


_CROSSCHECK_COLUMNS = (
    "V", "mode", "name", "axis", "report_re", "report_im", "consistent_re", "consistent_im",
    "linearized_re", "linearized_im", "fitted_re", "fitted_im", "fitted_re_spread",
    "fitted_im_spread", "window_begin", "window_end", "amplitude_deg", "peak_amplitude_deg",
    "mac", "weak_mac", "rel_linearized_consistent", "rel_linearized_report",
    "rel_fitted_linearized", "level1", "level2")


def _crosscheck_table(doc):
    import numpy as np
    nan = float("nan")
    rows = doc["modes"]

    def fitted(r, *path):
        f = r["fitted"]
        for p in path:
            if f is None:
                return nan
            f = f[p] if not isinstance(p, int) else f[p]
        return nan if f is None else f

    def num(f):
        return np.array([f(r) for r in rows], dtype=float)

    rel = lambda k: num(lambda r: nan if r["relative_difference"][k] is None
                        else r["relative_difference"][k])
    return {
        "V": num(lambda r: r["V"]), "mode": [r["mode"] for r in rows],
        "name": [r["name"] for r in rows], "axis": [r["axis"] for r in rows],
        "report_re": num(lambda r: r["report"]["re"]),
        "report_im": num(lambda r: r["report"]["im"]),
        "consistent_re": num(lambda r: r["consistent"]["re"]),
        "consistent_im": num(lambda r: r["consistent"]["im"]),
        "linearized_re": num(lambda r: r["linearized"]["re"]),
        "linearized_im": num(lambda r: r["linearized"]["im"]),
        "fitted_re": num(lambda r: fitted(r, "re")), "fitted_im": num(lambda r: fitted(r, "im")),
        "fitted_re_spread": num(lambda r: fitted(r, "spread", "re")),
        "fitted_im_spread": num(lambda r: fitted(r, "spread", "im")),
        "window_begin": num(lambda r: fitted(r, "window", 0)),
        "window_end": num(lambda r: fitted(r, "window", 1)),
        "amplitude_deg": num(lambda r: fitted(r, "amplitude_deg")),
        "peak_amplitude_deg": num(lambda r: fitted(r, "peak_amplitude_deg")),
        "mac": num(lambda r: r["mac"]),
        "weak_mac": ["true" if r["weak_mac"] else "false" for r in rows],
        "rel_linearized_consistent": rel("linearized_vs_consistent"),
        "rel_linearized_report": rel("linearized_vs_report"),
        "rel_fitted_linearized": rel("fitted_vs_linearized"),
        "level1": [r["level1"] for r in rows], "level2": [r["level2"] for r in rows]}


def crosscheck(scenario, speeds, axis=None, mode="least-stable", tether="quasi-static",
               nodes=40, added_mass="report", aero_axes=None, amplitude=0.5,
               max_amplitude=2.0, fit=True, threads=0, set=None):
    """The linear analysis against the nonlinear model, as ``kytoon crosscheck`` computes it.

    speeds: a speed or a list of speeds, m/s. mode: a physical name (swing, pitch, ...), a
    tracked name (long-1, lat-3, ...), a root "RE+IMi" (the mode nearest it),
    "least-stable" (the largest Re at each speed; the default here) or "all" (the command's
    default). axis: "longitudinal", "lateral" or "both" (default: the input's axes).
    tether, nodes, added_mass, aero_axes: the nonlinear model's; amplitude (deg) and
    max_amplitude (deg) of the perturbation and its fit window; fit=False: linearization
    only (--no-fit); threads: for the linearizations and the modes' simulations (0: every
    core; the results do not depend on it); set: {NAME: value}.

    Returns crosscheck.json's document as a dict (its "modes": per speed and mode the report,
    consistent, linearized and fitted roots, the MAC, the levels' verdicts, the fit's poles;
    each "response" entry names the files the command would write) plus "table":
    crosscheck.csv's columns (float64 arrays, NaN where the CSV cell is empty; text columns
    lists of str).
    """
    s = _scenario_of(scenario, "crosscheck")
    if isinstance(speeds, _numbers.Real) and not isinstance(speeds, bool):
        speeds = [speeds]
    try:
        speeds = [_real("speeds", v) for v in speeds]
    except TypeError:
        raise TypeError("speeds: expected a speed or a list of speeds, m/s") from None
    if not isinstance(mode, str):
        raise TypeError(f"mode: expected a str, got {type(mode).__name__}")
    if not isinstance(fit, bool):
        raise TypeError(f"fit: expected a bool, got {type(fit).__name__}")
    doc = _kytoon._crosscheck(
        s._core, speeds, _one_of("axis", axis, _AXES, True), mode,
        _one_of("tether", tether, ("quasi-static", "dynamic")), _int("nodes", nodes),
        _one_of("added_mass", added_mass, ("report", "body")),
        _one_of("aero_axes", aero_axes, ("stability", "wind"), True) or "",
        _real("amplitude", amplitude), _real("max_amplitude", max_amplitude), fit,
        _int("threads", threads), _assignments(set, "set"))
    doc["table"] = _crosscheck_table(doc)
    return doc


def dynalist(deck, out, force=False, component_data=None, modal_data=None):
    """Run a DYNALIST II deck (docs/dynalist.md), as ``kytoon dynalist DECK --out OUT``.

    The run writes its result folder ``out`` (docs/outputs.md, "kytoon dynalist": new, empty
    or an earlier dynalist result; force=True as --force), then its summary and tables are
    read back. component_data, modal_data: data files of an earlier run.

    Returns a dict: "folder" (out), "summary" (summary.json as a dict), "tables" ({relative
    path without ".csv", e.g. "system/roots" or "case-2/response/frf": columns as float64
    arrays or lists of str}) and "printed" (what the command prints).
    """
    out = _path(out, "out")
    printed = _kytoon._dynalist(
        _path(deck, "deck"), out, bool(force),
        None if component_data is None else _path(component_data, "component_data"),
        None if modal_data is None else _path(modal_data, "modal_data"))
    with open(_os.path.join(out, "summary.json"), encoding="utf-8") as f:
        summary = _json.load(f)
    tables = {}
    for root, dirs, files in _os.walk(out):
        dirs.sort()
        for name in sorted(files):
            if name.endswith(".csv"):
                rel = _os.path.relpath(_os.path.join(root, name), out)[:-4]
                tables[rel.replace(_os.sep, "/")] = _kytoon._read_table(_os.path.join(root, name))
    return {"folder": out, "summary": summary, "tables": tables, "printed": printed}
