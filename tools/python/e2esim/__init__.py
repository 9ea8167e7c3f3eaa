"""e2esim from Python: load a diagram, run it, step it, linearize it.

    >>> import e2esim
    >>> m = e2esim.load("examples/mirror_sos.xml", duration=10)
    >>> r = m.run(probes=["mirror.x_dot"])
    >>> r.t, r["x"], r.units["x"]

See docs/python.md for the whole interface and a worked example.
"""

import numpy as _np

__all__ = ["load", "sweep", "SweepResult", "Model", "Result", "StateSpace", "Simulator", "Error", "RunError"]


class Error(Exception):
    """A mistake in a diagram, a file it reads, or an argument: exit status 2
    on the command line. `file` and `line` say where (None if not in a file)."""

    def __init__(self, message, file=None, line=None):
        self.message = message
        self.file = file
        self.line = line
        where = f"{file}:{line}: " if file and line else (f"{file}: " if file else "")
        super().__init__(f"{where}error: {message}")


class RunError(Error):
    """A failure while running (a value that became NaN or infinite): exit
    status 1 on the command line."""


from . import _e2esim  # noqa: E402  (after the exceptions it raises)


# The arguments, checked here so that a mistake is an Error naming the
# argument (not a TypeError of the binding, nor a string split into letters).

def _names(arg, value):
    """A list of names: one string is one name."""
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    try:
        items = list(value)
    except TypeError:
        raise Error(f"{arg}: give a name or a list of names, not {type(value).__name__}") from None
    for v in items:
        if not isinstance(v, str):
            raise Error(f"{arg}: the names must be strings, not {type(v).__name__} ({v!r})")
    return items


def _name(arg, value):
    return _text(arg, value, "a name (a string)")


def _whole(arg, value, low, high, what):
    """A whole number (an int, or a float with no fraction: 1e3)."""
    integral = isinstance(value, (float, _np.floating)) and float(value).is_integer()
    if isinstance(value, bool) or not (isinstance(value, (int, _np.integer)) or integral):
        raise Error(f"{arg}: give {what}, not {value!r}")
    v = int(value)
    if not low <= v <= high:
        raise Error(f"{arg}: must be {what}, not {v}")
    return v


def _seed(arg, value):
    return _whole(arg, value, 0, 2**64 - 1, "a whole number from 0 to 2^64 - 1")


def _seconds(arg, value, what="a positive number of seconds"):
    """None, or a positive finite number."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float, _np.integer, _np.floating)):
        raise Error(f"{arg}: give {what}, not {value!r}")
    v = float(value)
    if not (v > 0 and _np.isfinite(v)):
        raise Error(f"{arg}: must be {what}, not {v}")
    return v


def _text(arg, value, what="a string"):
    if not isinstance(value, str):
        raise Error(f"{arg}: give {what}, not {type(value).__name__}")
    return value


def _frequencies(arg, value):
    """A number or a 1-D array of finite frequencies [Hz]."""
    try:
        f = _np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise Error(f"{arg}: give a number or a 1-D array of frequencies [Hz]") from None
    if f.ndim > 1:
        raise Error(f"{arg}: give a number or a 1-D array of frequencies, not an array of "
                    f"shape {f.shape}")
    f = _np.atleast_1d(f)
    if not _np.all(_np.isfinite(f)):
        raise Error(f"{arg}: the frequencies must be finite")
    return f


def _sets(value):
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise Error(f"set: give a dict {{name: value}}, not {type(value).__name__}")
    return value

Simulator = _e2esim.Simulator


class Result:
    """The probes of a run: `r[name]` the samples (numpy), `r.t` the times of
    the probes that record every step, `r.times(name)` any probe's times,
    `r.units`, `r.channels` (what each records), `r.every`, `r.rate`."""

    def __init__(self, raw):
        self._series = raw["series"]
        self.names = list(raw["names"])
        self.units = dict(raw["units"])
        self.channels = dict(raw["channels"])
        self.every = dict(raw["every"])
        self.rate = raw["rate"]
        self.steps = raw["steps"]
        self.t = _np.arange(self.steps) / self.rate

    def __getitem__(self, name):
        try:
            return self._series[name]
        except KeyError:
            raise KeyError(f"no probe '{name}' (probes: {', '.join(self.names)})") from None

    def __contains__(self, name):
        return name in self._series

    def __iter__(self):
        return iter(self.names)

    def times(self, name):
        """The times [s] of the samples of probe `name`."""
        n = len(self[name])
        return _np.arange(n) * (self.every[name] / self.rate)

    def timeseries(self, name):
        """Probe `name` as a gwpy TimeSeries (when gwpy is installed)."""
        try:
            from gwpy.timeseries import TimeSeries
        except ImportError as e:
            raise ImportError("timeseries() needs gwpy (pip install gwpy)") from e
        return TimeSeries(self[name], t0=0, dt=self.every[name] / self.rate, name=name,
                          channel=self.channels[name], unit=self.units[name] or None)

    def __repr__(self):
        return f"Result({self.steps} steps at {self.rate:g} Hz; probes: {', '.join(self.names)})"


class StateSpace:
    """x[k+1] = A x[k] + B u[k],  y[k] = C x[k] + D u[k]  (discrete, step dt).
    For python-control: control.ss(s.A, s.B, s.C, s.D, s.dt)."""

    def __init__(self, raw):
        self.A = _np.asarray(raw["A"])
        self.B = _np.asarray(raw["B"])
        self.C = _np.asarray(raw["C"])
        self.D = _np.asarray(raw["D"])
        self.dt = raw["dt"]
        self.states = list(raw["states"])
        self.inputs = list(raw["inputs"])
        self.outputs = list(raw["outputs"])

    def response(self, f):
        """The frequency response C (zI − A)⁻¹ B + D at f [Hz]: array [f, out, in]."""
        f = _np.atleast_1d(_np.asarray(f, dtype=float))
        n = self.A.shape[0]
        out = _np.empty((len(f), self.C.shape[0], self.B.shape[1]), dtype=complex)
        for j, x in enumerate(f):
            z = _np.exp(2j * _np.pi * x * self.dt)
            out[j] = self.C @ _np.linalg.solve(z * _np.eye(n) - self.A, self.B) + self.D
        return out

    def __repr__(self):
        return (f"StateSpace({len(self.states)} states, {len(self.inputs)} inputs, "
                f"{len(self.outputs)} outputs, dt={self.dt:g})")


class Model:
    """A loaded diagram (see load())."""

    def __init__(self, path, set=None, rate=None, duration=None, seed=0):
        sets = {str(k): str(v) for k, v in _sets(set).items()}
        self._m = _e2esim.Model(str(path), sets, _seconds("rate", rate, "a positive rate in Hz"),
                                _seconds("duration", duration), _seed("seed", seed))

    name = property(lambda self: self._m.name)
    file = property(lambda self: self._m.file)
    rate = property(lambda self: self._m.rate)
    duration = property(lambda self: self._m.duration)
    blocks = property(lambda self: self._m.blocks)
    probes = property(lambda self: self._m.probes)
    warnings = property(lambda self: self._m.warnings)

    def run(self, duration=None, probes=None, only=False, batch="exact", threads=1):
        """Runs the diagram as `e2esim run` does (bit for bit) and returns a
        Result. `probes`: more signals, ports, states or wildcards to record;
        `only=True` records those and not the diagram's own probes.
        `batch`, `threads`: as `run --batch` ("exact", "fast" or "off") and
        `run --threads`."""
        return Result(self._m._run(_seconds("duration", duration), _names("probes", probes),
                                   bool(only), _text("batch", batch),
                                   _whole("threads", threads, -2**31, 2**31 - 1, "a whole number")))

    def simulator(self):
        """A Simulator to step by step: set_input(name, value or array),
        step(n), output(name), state(), set_state(x), reset()."""
        return self._m.simulator()

    def linearize(self, inputs=(), outputs=()):
        """The linearized diagram as a StateSpace (as `e2esim linearize`)."""
        return StateSpace(self._m._linearize(_names("inputs", inputs), _names("outputs", outputs)))

    def modes(self):
        """The oscillating modes (list of dicts: f_hz, q, gamma, stability,
        uncertainty — how far rounding moves the mode, relative — and vector)
        and every eigenvalue (z, s), as `e2esim modes --json`."""
        return self._m._modes()

    def tf(self, input, output, f):
        """The linearized transfer function from `input` to `output` at the
        frequencies f [Hz] (complex array), as `e2esim tf`."""
        return self._m._tf(_name("input", input), _name("output", output), _frequencies("f", f))

    def budget(self, output, f):
        """The noise budget at the signal `output` (as `e2esim budget`): a dict
        with "terms", each noise source's ASD there at the frequencies f [Hz]
        (by the source's output name, in the diagram's order), and "total",
        their quadrature sum."""
        return self._m._budget(_name("output", output), _frequencies("f", f))

    def loop(self, open, f, fmin=0.01, fmax=None, points=2000):
        """The loop opened at the input `open` (as `e2esim loop`): a dict with
        the open-loop gain L = -y/d at the frequencies f [Hz] ("L", complex),
        the signal y that fed `open` ("driver"), and the margins found from
        fmin to fmax (default Nyquist): "unity_gain" (f_hz, phase_margin_deg,
        phase_deg) and "phase_crossover" (f_hz, gain_margin_db), each signed
        (negative where the loop is unstable at that crossing, docs/analysis.md),
        and "closed_loop": "stable", "marginal" or "unstable" (the diagram as
        written). The sensitivity is 1/(1 + L), the complementary
        sensitivity L/(1 + L)."""
        return self._m._loop(_name("open", open), _frequencies("f", f), float(fmin),
                             None if fmax is None else float(fmax),
                             _whole("points", points, *_e2esim.loop_points,
                                    "a whole number of frequencies from {} to {}".format(
                                        *_e2esim.loop_points)))

    def __repr__(self):
        return f"Model('{self.file}': {len(self.blocks)} blocks at {self.rate:g} Hz)"


def load(path, set=None, rate=None, duration=None, seed=0):
    """Loads a diagram. `set`: {name: value} as --set; `rate`, `duration`,
    `seed` as the command line's options."""
    return Model(path, set=set, rate=rate, duration=duration, seed=seed)


def _axis_text(name, values):
    """An axis as `--set` gives it: NAME=a:b:n[:log] as a string, or a list."""
    if not isinstance(name, str):
        raise Error(f"set: the names must be strings, not {type(name).__name__} ({name!r})")
    if isinstance(values, str):
        return f"{name}={values}"
    if isinstance(values, (int, float, _np.integer, _np.floating)) and not isinstance(values, bool):
        values = [values]  # one value
    try:
        values = list(values)
    except TypeError:
        raise Error(f"set['{name}']: give a value, a list of values or a range 'a:b:n', not "
                    f"{type(values).__name__}") from None
    texts = []
    for v in values:
        if isinstance(v, (float, _np.floating)):
            texts.append(repr(float(v)))
        else:
            texts.append(str(v))
    if not texts or any("," in t or t == "" for t in texts):
        raise Error(f"sweep: the values of {name} must be a non-empty list of values without commas")
    return f"{name}=" + ",".join(texts)


class SweepResult:
    """What `e2esim sweep` writes to its HDF5 file, as numpy arrays:

    `members["setting" | "seed" | "status" | "seconds" | "message"]`, one
    entry per member (status 1 ok, 2 failed); `settings[name]` the values of
    each setting; `probes`, `dx`, `units`; and by `reduce`: `runs[m][probe]`
    (none), `rms[probe]` (rms), `min[probe]`, `max[probe]` (minmax), or
    `f_of[probe]`, `asd[probe]` (members × f), `median[probe]`, `p05[probe]`,
    `p95[probe]` (settings × f) (asd). `f` is the frequencies all probes
    share; probes recorded at other intervals have their own grids, and then
    `f` is None (use `f_of`)."""

    def __init__(self, raw):
        self.__dict__.update(raw)
        if "f_of" in raw and "f" not in raw:
            self.f = None
        self.failed = [m for m, s in enumerate(self.members["status"]) if s != 1]

    def __repr__(self):
        n = len(self.members["seed"])
        return f"<e2esim.SweepResult: {n} members, {len(self.failed)} failed>"


def sweep(path, set=None, seeds=1, seed=0, threads=0, reduce="none", duration=None, rate=None,
          probes=(), segment=0):
    """Runs a sweep as `e2esim sweep` does (docs/sweeps.md) and returns its
    results. `set` maps a parameter's name to a list of values or to a range
    "a:b:n" / "a:b:n:log" (their cartesian product, the first slowest);
    member m is setting m // seeds with run seed `seed + m % seeds`.
    A failing member is recorded (`members["message"]`), not raised."""
    axes = [_axis_text(k, v) for k, v in _sets(set).items()]
    return SweepResult(_e2esim._sweep(
        str(path), axes, _whole("seeds", seeds, 1, 10_000_000, "a whole number from 1 to 10000000"),
        _seed("seed", seed), _whole("threads", threads, 0, 256, "a whole number from 0 (every core) to 256"),
        _text("reduce", reduce), _seconds("duration", duration),
        _seconds("rate", rate, "a positive rate in Hz"), _names("probes", probes),
        _whole("segment", segment, 0, 2**31 - 1, "a whole number of samples (0: the default)")))
