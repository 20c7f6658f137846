"""Scenario files (TOML) -> validated dataclasses -> the span model.

Each section maps one-to-one onto a dataclass constructor:

    [conductor]     -> ConductorSpec      name = "ACSR Drake" or inline values; bending_stiffness
    [span]          -> SpanSpec           length_m; exactly one of tension_rts, tension_n,
                                          catenary_parameter_m (H/w); ends
    [simulation]    -> SimulationSpec     duration_s, max_frequency_hz, dx_m, dt_s, seed
    [self_damping]  -> cable.damping.SelfDamping
    [[dampers]], [wind], [output]  -> span/sections.py

Unknown sections and keys are errors. Every problem found is reported, each with its key path, in
one `InputError` line.
"""

from __future__ import annotations

import tomllib

import tomli_w
from dataclasses import dataclass, field, fields
from pathlib import Path

from cable.conductor import Conductor, Layer, find_conductor
from cable.damping import SelfDamping
from cable.errors import InputError
from cable.grid import choose_grid
from cable.model import ENDS, SpanModel
from wind.shedding import STROUHAL_STRANDED, shedding_frequency

from .problems import Problems
from .sections import DamperSpec, OutputSpec, WindSpec, parse_dampers, parse_output, parse_wind

#: Standard gravity [m/s^2] for the catenary parameter H / w = T / (m g).
GRAVITY = 9.80665
#: Wind speed [m/s] whose Strouhal frequency is the default self-damping reference when no wind is set.
REFERENCE_WIND_M_S = 3.0
#: Shortest span accepted [m].
MIN_SPAN_M = 10.0

INLINE_CONDUCTOR_KEYS = ("diameter_m", "mass_kg_per_m", "rts_n", "ei_min_nm2", "ei_max_nm2",
                         "outer_wire_diameter_m", "outer_modulus_pa", "layer_count")


@dataclass(frozen=True)
class ConductorSpec:
    """The [conductor] section: a catalogue name or inline values, and the EI of the dynamic model."""

    conductor: Conductor
    bending_stiffness: str | float = "max"

    @property
    def ei_nm2(self) -> float:
        return self.conductor.bending_stiffness(self.bending_stiffness)


@dataclass(frozen=True)
class SpanSpec:
    """The [span] section: length [m], tension [N] and boundary condition."""

    length_m: float
    tension_n: float
    ends: str = "clamped"


@dataclass(frozen=True)
class SimulationSpec:
    """The [simulation] section: duration [s], resolved band [Hz], optional grid, seed."""

    duration_s: float = 60.0
    max_frequency_hz: float = 150.0
    dx_m: float | None = None
    dt_s: float | None = None
    seed: int = 1


@dataclass(frozen=True)
class Scenario:
    """A whole scenario, validated."""

    conductor: ConductorSpec
    span: SpanSpec
    simulation: SimulationSpec = field(default_factory=SimulationSpec)
    self_damping: SelfDamping = field(default_factory=SelfDamping)
    dampers: tuple[DamperSpec, ...] = ()
    wind: WindSpec = field(default_factory=WindSpec)
    output: OutputSpec = field(default_factory=OutputSpec)
    text: str = ""

    def reference_frequency_hz(self) -> float:
        """Default self-damping reference frequency [Hz]: Strouhal at the wind speed, or at
        REFERENCE_WIND_M_S without wind."""
        speed = self.wind.speed_m_s if self.wind.active else REFERENCE_WIND_M_S
        strouhal = self.wind.strouhal if self.wind.active else STROUHAL_STRANDED
        return shedding_frequency(speed, self.conductor.conductor.diameter_m, strouhal)

    def build_model(self) -> SpanModel:
        """The finite-difference span model (grid chosen or checked, cable/grid.py)."""
        cond = self.conductor.conductor
        ei = self.conductor.ei_nm2
        sim = self.simulation
        grid = choose_grid(self.span.length_m, self.span.tension_n, cond.mass_kg_per_m, ei,
                           sim.max_frequency_hz, dx_m=sim.dx_m, dt_s=sim.dt_s)
        damping = self.self_damping.equivalent_viscous(self.span.tension_n, cond, self.reference_frequency_hz())
        return SpanModel(self.span.length_m, self.span.tension_n, cond.mass_kg_per_m, ei,
                         self.span.ends, damping, grid)


def _section(data, name, problems, required):
    if name not in data:
        if required:
            problems.add(name, "missing section")
        return None
    table = data[name]
    if not isinstance(table, dict):
        problems.add(name, "must be a table ([name] section)")
        return None
    return table


def _conductor(table, problems) -> ConductorSpec | None:
    problems.unknown(table, "conductor", ("name", "bending_stiffness", "layers", "source", *INLINE_CONDUCTOR_KEYS))
    choice = table.get("bending_stiffness", "max")
    if isinstance(choice, str) and choice not in ("min", "max"):
        problems.add("conductor.bending_stiffness", f"{choice!r} is not 'min', 'max' or a value in N m^2")
        choice = None
    elif not isinstance(choice, str):
        choice = problems.number(table, "conductor", "bending_stiffness", minimum=0.0)
    inline = [key for key in INLINE_CONDUCTOR_KEYS if key in table]
    try:
        if inline or "layers" in table:
            values = {key: problems.number(table, "conductor", key, minimum=0.0,
                                           integer=(key == "layer_count"))
                      for key in ("diameter_m", "mass_kg_per_m", "rts_n")}
            if any(v is None for v in values.values()):
                problems.add("conductor", "inline conductors need diameter_m, mass_kg_per_m and rts_n")
                return None
            name = str(table.get("name", "inline conductor"))
            if "layers" in table:
                layers = table["layers"]
                if not isinstance(layers, list) or not layers:
                    problems.add("conductor.layers", "must be a list of {kind, count, wire_diameter_m, modulus_pa}")
                    return None
                conductor = Conductor.from_layers(name, layers=[Layer(**layer) for layer in layers],
                                                  ei_min_nm2=table.get("ei_min_nm2"),
                                                  ei_max_nm2=table.get("ei_max_nm2"),
                                                  source=str(table.get("source", "scenario file")), **values)
            else:
                missing = [key for key in INLINE_CONDUCTOR_KEYS if key not in table]
                if missing:
                    problems.add("conductor", f"inline conductor without layers needs {', '.join(missing)}")
                    return None
                conductor = Conductor(name=name, source=str(table.get("source", "scenario file")),
                                      **{key: table[key] for key in INLINE_CONDUCTOR_KEYS})
        elif "name" in table:
            if not isinstance(table["name"], str):
                problems.add("conductor.name", f"must be a string, got {table['name']!r}")
                return None
            conductor = find_conductor(table["name"])
        else:
            problems.add("conductor.name", "missing (a catalogue name, or inline values)")
            return None
    except (InputError, TypeError) as error:
        problems.error("conductor", error)
        return None
    if choice is None:
        return None
    return ConductorSpec(conductor=conductor, bending_stiffness=choice)


def _span(table, problems, conductor: Conductor | None) -> SpanSpec | None:
    problems.unknown(table, "span", ("length_m", "tension_rts", "tension_n", "catenary_parameter_m", "ends"))
    length = problems.number(table, "span", "length_m", required=True, minimum=MIN_SPAN_M, exclusive=False)
    given = [key for key in ("tension_rts", "tension_n", "catenary_parameter_m") if key in table]
    ends = table.get("ends", "clamped")
    if ends not in ENDS:
        problems.add("span.ends", f"{ends!r} is not one of {', '.join(ENDS)}")
    if len(given) != 1:
        problems.add("span", "give exactly one of tension_rts, tension_n, catenary_parameter_m"
                     + (f" (got {', '.join(given)})" if given else ""))
        return None
    key = given[0]
    value = problems.number(table, "span", key, minimum=0.0)
    if value is None or conductor is None:
        return None
    tension = {"tension_rts": value * conductor.rts_n, "tension_n": value,
               "catenary_parameter_m": value * conductor.mass_kg_per_m * GRAVITY}[key]
    if tension > conductor.rts_n:
        problems.add(f"span.{key}", f"gives a tension of {tension:.4g} N above the RTS {conductor.rts_n:.4g} N")
        return None
    if length is None or ends not in ENDS:
        return None
    return SpanSpec(length_m=length, tension_n=tension, ends=ends)


def _simulation(table, problems) -> SimulationSpec | None:
    problems.unknown(table, "simulation", [f.name for f in fields(SimulationSpec)])
    values = {
        "duration_s": problems.number(table, "simulation", "duration_s", default=60.0, minimum=0.0),
        "max_frequency_hz": problems.number(table, "simulation", "max_frequency_hz", default=150.0,
                                            minimum=0.0, maximum=2000.0),
        "dx_m": problems.number(table, "simulation", "dx_m", minimum=0.0),
        "dt_s": problems.number(table, "simulation", "dt_s", minimum=0.0),
        "seed": problems.number(table, "simulation", "seed", default=1, minimum=0, exclusive=False, integer=True),
    }
    for key in ("duration_s", "max_frequency_hz", "seed"):
        if values[key] is None:
            return None
    return SimulationSpec(**values)


def _self_damping(table, problems) -> SelfDamping | None:
    problems.unknown(table, "self_damping", [f.name for f in fields(SelfDamping)])
    try:
        return SelfDamping(**table)
    except (InputError, TypeError) as error:
        problems.error("self_damping", error)
        return None


SECTIONS = ("conductor", "span", "simulation", "self_damping", "dampers", "wind", "output")


def scenario_from_dict(data: dict, text: str = "") -> Scenario:
    """Validate a parsed scenario; raise InputError listing every problem with its key path."""
    problems = Problems()
    if not isinstance(data, dict):
        raise InputError("scenario: must be a TOML table")
    problems.unknown(data, "scenario", SECTIONS)
    conductor_table = _section(data, "conductor", problems, required=True)
    conductor = _conductor(conductor_table, problems) if conductor_table is not None else None
    span_table = _section(data, "span", problems, required=True)
    span = _span(span_table, problems, conductor.conductor if conductor else None) if span_table is not None else None
    sim_table = _section(data, "simulation", problems, required=False)
    simulation = _simulation(sim_table, problems) if sim_table is not None else SimulationSpec()
    damping_table = _section(data, "self_damping", problems, required=False)
    damping = _self_damping(damping_table, problems) if damping_table is not None else SelfDamping()
    length = span.length_m if span else None
    dampers = parse_dampers(data.get("dampers", []), problems, length)
    wind_table = _section(data, "wind", problems, required=False)
    wind = parse_wind(wind_table, problems) if wind_table is not None else WindSpec()
    output_table = _section(data, "output", problems, required=False)
    output = parse_output(output_table, problems) if output_table is not None else OutputSpec()
    if output and output.probes_m and length is not None:
        for k, x in enumerate(output.probes_m):
            if not 0 <= x <= length:
                problems.add(f"output.probes_m.{k}", f"{x:g} m is off the span [0, {length:g}] m")
    problems.raise_if_any()
    return Scenario(conductor=conductor, span=span, simulation=simulation, self_damping=damping,
                    dampers=tuple(dampers), wind=wind, output=output, text=text)


def set_key(data: dict, key_path: str, value):
    """Set a dotted key path ("wind.speed_m_s", "dampers.0.distance_m") in a parsed scenario.

    Tables along the path are created if missing; list items are addressed by index and must exist.
    """
    parts = key_path.split(".")
    node = data
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        where = ".".join(parts[:depth + 1])
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise InputError(f"{where}: no item {part} (the list has {len(node)})")
            if last:
                node[int(part)] = value
            else:
                node = node[int(part)]
        elif isinstance(node, dict):
            if last:
                node[part] = value
            else:
                node = node.setdefault(part, {})
        else:
            raise InputError(f"{where}: {'.'.join(parts[:depth])} is a value, not a table or list")
    return data


def parse_setting(text: str) -> tuple[str, object]:
    """KEY=VALUE of --set, VALUE read as a TOML value (a bare word is a string)."""
    if "=" not in text:
        raise InputError(f"--set: {text!r} is not KEY=VALUE")
    key, raw = (part.strip() for part in text.split("=", 1))
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def read_scenario_data(path) -> dict:
    """Parse a scenario file into a dict (TOML errors reported with the file name)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise InputError(f"{path}: cannot read ({error.strerror})") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text file") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"{path}: not valid TOML ({error})") from None


def load_scenario(path, settings=()) -> Scenario:
    """Read, apply --set KEY=VALUE settings, and validate a scenario file.

    The scenario's `text` is the TOML as run (after the settings).
    """
    data = read_scenario_data(path)
    for setting in settings:
        set_key(data, *parse_setting(setting))
    return scenario_from_dict(data, tomli_w.dumps(data))
