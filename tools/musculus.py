"""musculus from Python: run a coupled simulation with a parameter dict, load what it wrote.

A study in ten lines (from the project root; `PYTHONPATH=tools /usr/bin/python3 study.py`):

    import musculus

    runs = {}
    for d in (6, 5, 4):  # fibre diameter (mm): more, thinner fibres
        runs[d] = musculus.run({"Anatomy/Fibre diameter": d, "Coupling/End time": 50},
                               scenario="scenarios/quick.prm", output_dir=f"output/d{d}", plot=False)
    for d, r in runs.items():
        print(d, r.summary["counts"]["n_fibres"], r.force["force_N"].max(), r.smoothness().r2_published)
    musculus.plot_smoothness(runs.values(), filename="output/diameters.png")

What is here:
  run(parameters, scenario=None, output_dir=..., binary=None, ...) -> Result
      runs `musculus run SCENARIO --output-dir DIR -p 'Subsection/Entry=value' ...` and waits for it (its
      output is shown as it comes); raises UsageError (exit status 2) or InputError (exit status 1: bad
      input, a failed solver), both MusculusError, with musculus's message, exit status and command line.
      parameters: {"Coupling/End time": 20}, nested subsections as {"Anatomy": {"Template": {...}}} or
      "Anatomy/Template/Elements along length"; values: numbers, True/False, lists (", "-separated), str.
  load(DIR) -> Result     a run's output folder: .summary (summary.json as a dict), .force and .firings
      (force.csv, firings.csv as Tables: table["force_N"] is a numpy array, table.columns the header),
      .completed, .smoothness(column="force_N") (Eq. 20 from force.csv).
  smoothness(t, y, order=6)   the 6th-order least-squares fit of Eq. 20 and both R^2 (as summary.json).
  plot_smoothness(results, ...)   the force curves with their fits and R^2 (tools/plot_study.py's figure).
  find_binary(binary=None)   the argument, else $MUSCULUS_BINARY, else build/musculus beside this tools/
      folder (or PREFIX/bin/musculus when installed), else `musculus` in PATH.
  parameter_arguments(parameters)   the `-p` arguments of a parameter dict.

Standard library only, except the tables and the smoothness (numpy) and plot_smoothness (matplotlib): Debian's
python3-numpy and python3-matplotlib, in /usr/bin/python3. Running and summary.json need neither.
"""
import codecs
import collections.abc
import csv
import json
import math
import os
import shlex
import shutil
import subprocess
import sys
import threading

HERE = os.path.dirname(os.path.abspath(__file__))

# The exit status of every musculus subcommand (README, "Exit status").
EXIT_STATUS = {
    0: "success",
    1: "an error while running: bad input or a solver that failed",
    2: "a usage error: an unknown subcommand or option, a missing argument",
}


class MusculusError(RuntimeError):
    """musculus exited with a status other than 0. Attributes: command (argv list), returncode, stderr
    (all that musculus wrote to its standard error)."""

    def __init__(self, command, returncode, stderr):
        self.command = list(command)
        self.returncode = returncode
        self.stderr = stderr
        if returncode < 0:
            what = f"was killed by signal {-returncode}"
        else:
            what = f"exited with status {returncode}"
            if returncode in EXIT_STATUS:
                what += f" ({EXIT_STATUS[returncode]})"
        lines = [l.rsplit("\r", 1)[-1] for l in stderr.splitlines()]
        lines = [l for l in lines if l.strip()][-20:]
        message = f"musculus {what}"
        if lines:
            message += ":\n  " + "\n  ".join(lines)
        message += "\n  command: " + shlex.join(self.command)
        super().__init__(message)


class InputError(MusculusError):
    """Exit status 1: bad input (a missing or malformed file, a parameter out of range), a solver that
    failed, an internal error."""


class UsageError(MusculusError):
    """Exit status 2: an unknown subcommand or option, a missing argument, an unknown -p entry's syntax."""


def find_binary(binary=None):
    """The musculus program: @p binary (a path, or a name looked up in PATH), else $MUSCULUS_BINARY, else
    build/musculus beside this tools/ folder, else PREFIX/bin/musculus of an installed copy
    (PREFIX/share/musculus/tools/musculus.py), else `musculus` in PATH. FileNotFoundError if none."""
    for given, origin in ((binary, "the binary argument"), (os.environ.get("MUSCULUS_BINARY"), "MUSCULUS_BINARY")):
        if given:
            found = given if os.sep in given else shutil.which(given)
            if found is None or not os.access(found, os.X_OK) or os.path.isdir(found):
                raise FileNotFoundError(f"musculus: {origin} '{given}' is not an executable program")
            return found
    built = os.path.join(os.path.dirname(HERE), "build", "musculus")
    # Installed (cmake --install): this file in PREFIX/share/musculus/tools/, the program in PREFIX/bin/.
    installed = os.path.normpath(os.path.join(HERE, "..", "..", "..", "bin", "musculus"))
    for candidate in (built, installed):
        if os.access(candidate, os.X_OK) and not os.path.isdir(candidate):
            return candidate
    in_path = shutil.which("musculus")
    if in_path:
        return in_path
    raise FileNotFoundError(f"musculus: no program found: not given, MUSCULUS_BINARY not set, no {built} "
                            "(build it with `make`), no musculus in PATH")


def format_value(value):
    """A Python value as a parameter file writes it: true/false, numbers that read back to the same
    double, lists separated by ', '."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"musculus: parameter value {value} is not a finite number")
        return repr(value)
    if isinstance(value, (list, tuple)):
        return ", ".join(format_value(v) for v in value)
    if value is None:
        return ""
    text = str(value)
    if "\n" in text:
        raise ValueError(f"musculus: parameter value {text!r} holds a line break")
    return text


def parameter_arguments(parameters):
    """The `-p 'Subsection/Entry=value'` arguments (a flat list: '-p', 'A/B=v', ...) of @p parameters: a
    mapping {"Subsection/Entry": value} (values that are mappings are subsections), or a sequence of
    'Subsection/Entry=value' strings or (path, value) pairs, applied in order."""
    if parameters is None:
        return []
    if isinstance(parameters, str):
        parameters = [parameters]
    if isinstance(parameters, collections.abc.Mapping):
        items = list(_flatten(parameters, ""))
    else:
        items = []
        for p in parameters:
            if isinstance(p, str):
                path, equal, value = p.partition("=")
                if not equal or not path:
                    raise ValueError(f"musculus: parameter '{p}' is not 'Subsection/Entry=value'")
                items.append((path, value))
            else:
                path, value = p
                items.extend(_flatten({path: value}, ""))
    arguments = []
    for path, value in items:
        if "=" in path or not path.strip("/"):
            raise ValueError(f"musculus: parameter name '{path}' is not 'Subsection/Entry'")
        arguments += ["-p", f"{path}={value if isinstance(value, str) else format_value(value)}"]
    return arguments


def _flatten(mapping, prefix):
    for key, value in mapping.items():
        path = f"{prefix}{key}"
        if isinstance(value, collections.abc.Mapping):
            yield from _flatten(value, path + "/")
        else:
            yield path, format_value(value)


def command(parameters=None, scenario=None, output_dir=None, binary=None, *, mesh=None, resume=None,
            stop_at=None, plot=True, quiet=False):
    """The command line of run() (a list; the program resolved by find_binary)."""
    if output_dir is None and resume is None:
        raise ValueError("musculus: give output_dir (or resume, the folder of a stopped run)")
    argv = [find_binary(binary), "run"]
    if scenario is not None:
        argv.append(os.fspath(scenario))
    if output_dir is not None:
        argv += ["--output-dir", os.fspath(output_dir)]
    if not plot:
        argv.append("--no-plot")
    argv += parameter_arguments(parameters)
    if mesh is not None:
        argv += ["--mesh", os.fspath(mesh)]
    if resume is not None:
        argv += ["--resume", os.fspath(resume)]
    if stop_at is not None:
        argv += ["--stop-at", format_value(float(stop_at))]
    if quiet:
        argv.append("--quiet")
    return argv


def run(parameters=None, scenario=None, output_dir=None, binary=None, *, mesh=None, resume=None,
        stop_at=None, plot=True, quiet=False, echo=True, cwd=None, env=None):
    """Runs `musculus run` (see command()) and returns the Result of its output folder.

    scenario: the parameter file (None: the published baseline); parameters: overrides of its entries
    (parameter_arguments()); output_dir, or resume: the folder of a stopped run to continue (musculus
    --resume); stop_at: stop with a checkpoint at this simulated time (ms); plot=False: no run.png;
    quiet: no progress; echo=False: do not copy musculus's output to sys.stdout/sys.stderr (it is still
    collected for the error). cwd, env: of the process (relative paths are relative to cwd).
    Raises UsageError (exit status 2), InputError (1) or MusculusError (any other failure)."""
    argv = command(parameters, scenario, output_dir, binary, mesh=mesh, resume=resume, stop_at=stop_at,
                   plot=plot, quiet=quiet)
    process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd, env=env)
    stderr = []
    threads = [threading.Thread(target=_copy, args=(process.stdout, sys.stdout if echo else None, None)),
               threading.Thread(target=_copy, args=(process.stderr, sys.stderr if echo else None, stderr))]
    for t in threads:
        t.daemon = True
        t.start()
    try:
        process.wait()
    except KeyboardInterrupt:
        # musculus got the SIGINT too: it finishes the step, writes its checkpoint and exits.
        process.wait()
        raise
    finally:
        for t in threads:
            t.join()
    if process.returncode != 0:
        kind = {1: InputError, 2: UsageError}.get(process.returncode, MusculusError)
        raise kind(argv, process.returncode, "".join(stderr))
    directory = output_dir if output_dir is not None else resume
    if cwd is not None:
        directory = os.path.join(cwd, directory)
    return Result(directory, command=argv)


def _copy(pipe, stream, collected):
    """Copies @p pipe to @p stream (if any) as it comes, and into the list @p collected (if any)."""
    decoder = codecs.getincrementaldecoder("utf-8")(errors="replace")
    while True:
        chunk = os.read(pipe.fileno(), 65536)
        text = decoder.decode(chunk, final=not chunk)
        if text:
            if collected is not None:
                collected.append(text)
            if stream is not None:
                stream.write(text)
                stream.flush()
        if not chunk:
            break
    pipe.close()


def _numpy():
    try:
        import numpy
    except ImportError as e:
        raise ImportError(f"musculus: the tables need numpy, which does not import in {sys.executable} ({e}); "
                          "install Debian's python3-numpy and use /usr/bin/python3") from e
    return numpy


class Table:
    """The columns of a CSV file by the names of its header: table["force_N"] (or table.force_N) is a numpy
    array (float64; int64 for the motor unit 'mu'); table.columns the names in order;
    len(table) the number of rows; table.to_array() the values as a (rows, columns) float array."""

    def __init__(self, columns, arrays, filename=None):
        self.columns = tuple(columns)
        self._arrays = dict(zip(self.columns, arrays))
        self.filename = filename

    def __getitem__(self, name):
        try:
            return self._arrays[name]
        except KeyError:
            raise KeyError(f"no column '{name}' in {self.filename or 'the table'}; "
                           f"its columns: {', '.join(self.columns)}") from None

    def __getattr__(self, name):
        if name.startswith("_") or name not in self.__dict__.get("_arrays", {}):
            raise AttributeError(name)
        return self._arrays[name]

    def __contains__(self, name):
        return name in self._arrays

    def __iter__(self):
        return iter(self.columns)

    def __len__(self):
        return len(self._arrays[self.columns[0]]) if self.columns else 0

    def keys(self):
        return self.columns

    def items(self):
        return [(c, self._arrays[c]) for c in self.columns]

    @property
    def shape(self):
        return len(self), len(self.columns)

    def to_array(self):
        np = _numpy()
        return np.column_stack([self._arrays[c].astype(float) for c in self.columns]) if self.columns \
            else np.empty((0, 0))

    def __repr__(self):
        return f"Table({self.filename or ''!s}: {len(self)} rows; {', '.join(self.columns)})"


# Columns read as integers (int64); every other column is float64, whatever its values look like.
INTEGER_COLUMNS = ("mu",)


def read_table(filename, integer_columns=INTEGER_COLUMNS):
    """A CSV file with a header line (lines starting with '#' and blank lines skipped) as a Table: the
    columns named in @p integer_columns as int64 arrays, the others as float64 (empty values: nan)."""
    np = _numpy()
    with open(filename, newline="") as f:
        rows = [(i, r) for i, r in enumerate(csv.reader(f), start=1) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"{filename}: no header line")
    header = [h.strip() for h in rows[0][1]]
    for line, r in rows[1:]:
        if len(r) != len(header):
            raise ValueError(f"{filename}:{line}: {len(r)} values, the header names {len(header)} columns")
    arrays = []
    for j, name in enumerate(header):
        values = [r[j].strip() for _, r in rows[1:]]
        try:
            if name in integer_columns:
                arrays.append(np.array([int(v) for v in values], dtype=np.int64))
            else:
                arrays.append(np.array([float(v) if v else math.nan for v in values], dtype=float))
        except ValueError as e:
            raise ValueError(f"{filename}: column '{name}': {e}") from None
    return Table(header, arrays, filename)


class Result:
    """The output folder of a `musculus run`, read when first asked for: summary (summary.json as a dict),
    force (force.csv: t_ms, force_N, force_above_rest_N, ..., E), firings (firings.csv: time_ms, mu),
    cell_states (cell_states.csv: t_ms, slow_A_1, slow_A_2, ..., fast_K_t, ...),
    motor_unit_states (motor_unit_states.csv: t_ms, mu1_slow_A_2, ..., per MU its mean A_2),
    completed (the summary says the run reached its end time), smoothness() (Eq. 20)."""

    def __init__(self, directory, command=None):
        self.directory = os.fspath(directory)
        self.command = command
        self._cache = {}

    def path(self, name):
        return os.path.join(self.directory, name)

    def _load(self, name, reader):
        if name not in self._cache:
            filename = self.path(name)
            if not os.path.exists(filename):
                raise FileNotFoundError(f"musculus: {filename} does not exist (not the output folder of a run, "
                                        "or a run that stopped before writing it)")
            self._cache[name] = reader(filename)
        return self._cache[name]

    @property
    def summary(self):
        return self._load("summary.json", _read_json)

    @property
    def force(self):
        return self._load("force.csv", read_table)

    @property
    def firings(self):
        return self._load("firings.csv", read_table)

    @property
    def cell_states(self):
        return self._load("cell_states.csv", read_table)

    @property
    def motor_unit_states(self):
        return self._load("motor_unit_states.csv", read_table)

    @property
    def completed(self):
        return bool(self.summary.get("completed", False))

    def smoothness(self, column="force_N", order=6):
        """smoothness() of force.csv's @p column over t_ms: summary.json's r2_published and r2 for
        force_N, r2_published_above_rest and r2_above_rest for force_above_rest_N."""
        return smoothness(self.force["t_ms"], self.force[column], order)

    def __repr__(self):
        return f"Result({self.directory!r})"


def _read_json(filename):
    with open(filename) as f:
        return json.load(f)


def load(directory):
    """The Result of a run's output folder (what run() returns)."""
    if not os.path.isdir(directory):
        raise FileNotFoundError(f"musculus: output folder '{directory}' does not exist")
    return Result(directory)


Smoothness = collections.namedtuple("Smoothness", "r2_published r2 fit coefficients")
Smoothness.__doc__ = """Eq. 20: r2_published = 1 - SSE / (sum y^2 + (sum y)^2 / n) as published; r2 = 1 - SSE /
sum (y - mean y)^2; fit: the polynomial's values at the samples; coefficients in u = (2 t - t_0 - t_n) /
(t_n - t_0), lowest order first."""


def smoothness(t, y, order=6):
    """The least-squares polynomial of @p order (6 in the original) through y(t) and both R^2 of Eq. 20,
    as musculus computes them for summary.json (src/coupling/smoothness.cc: the scaled variable u in
    [-1, 1], which keeps the fit well conditioned)."""
    np = _numpy()
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    n = len(t)
    if y.shape != t.shape or t.ndim != 1:
        raise ValueError("smoothness: t and y must be 1-D and of the same length")
    if n <= order + 1:
        raise ValueError(f"smoothness: a polynomial of order {order} needs more than {order + 1} samples, "
                         f"the force curve has {n}")
    if not t[-1] > t[0]:
        raise ValueError("smoothness: the force curve's times must increase")
    u = (2 * t - t[0] - t[-1]) / (t[-1] - t[0])
    V = np.vander(u, order + 1, increasing=True)
    c = np.linalg.lstsq(V, y, rcond=None)[0]
    fit = V @ c
    sse = float(np.sum((y - fit) ** 2))
    total = float(y.sum())
    sst = float(np.sum((y - total / n) ** 2))
    r2_published = 1 - sse / (float(y @ y) + total * total / n)
    r2 = 1 - sse / sst if sst > 0 else (1.0 if sse == 0 else 0.0)
    return Smoothness(r2_published, r2, fit, c)


def plot_smoothness(results, ax=None, column="force_N", labels=None, filename=None):
    """The force curves of @p results (Results, or output folders; one or several) solid, with their
    6th-order fits (Eq. 20) dashed and R^2 in the legend. Draws into @p ax (else a new figure); writes
    @p filename if given. Returns the axes. Needs matplotlib."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError(f"musculus: plot_smoothness needs matplotlib, which does not import in "
                          f"{sys.executable} ({e}); install Debian's python3-matplotlib, use /usr/bin/python3") from e
    if isinstance(results, (Result, str, os.PathLike)):
        results = [results]
    results = [r if isinstance(r, Result) else load(r) for r in results]
    if labels is None:
        labels = [os.path.basename(os.path.normpath(r.directory)) for r in results]
    if ax is None:
        fig, ax = plt.subplots(figsize=(9, 5))
    for k, (r, label) in enumerate(zip(results, labels)):
        t, y = r.force["t_ms"], r.force[column]
        s = smoothness(t, y)
        counts = r.summary.get("counts", {}) if os.path.exists(r.path("summary.json")) else {}
        if "n_fibres" in counts:
            label = f"{label}: {counts['n_fibres']} fibres, {counts.get('n_motor_units', '?')} MUs"
        ax.plot(t, y, color=f"C{k}", lw=1, label=f"{label}, R^2 = {s.r2_published:.6f}")
        ax.plot(t, s.fit, color=f"C{k}", lw=1.5, ls="--")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("force (N)" if column.endswith("_N") else column)
    ax.set_title("force curves (solid) and 6th-order fits (dashed), R^2 of Eq. 20")
    ax.legend(fontsize=8)
    if filename is not None:
        ax.figure.tight_layout()
        ax.figure.savefig(filename, dpi=120)
    return ax
