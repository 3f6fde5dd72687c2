"""alley sweep --slurm: a sweep's jobs as a Slurm job array (docs/sweep.md).

  DIR/jobs.txt       one shell command line per job (as --emit-jobs prints them)
  DIR/sweep.sbatch   the job array: task T runs lines (T-1)*CHUNK+1 .. T*CHUNK of jobs.txt one
                     after the other; its log is DIR/slurm/task-T.out; it exits 1 if a job failed
  DIR/merge.sbatch   alley sweep --merge DIR, submitted to run once the array has ended (afterany:
                     also after a failed task, so that the merge names the jobs without results
                     and exits 1); its output, the merged table, is DIR/slurm/merge.out

Every path in the scripts is absolute (a cluster's nodes share the file system of the checkout,
its build and the sweep directory). With --submit both are handed to sbatch and the ids printed;
without, the two sbatch commands are."""
import math
import os
import re
import shlex
import shutil
import subprocess
import sys

from sweep_table import UsageError

# Slurm's --time forms: MIN, MIN:SEC, H:MIN:SEC, D-H, D-H:MIN, D-H:MIN:SEC, or no limit.
TIME_LIMIT = re.compile(r"^(\d+-\d+(:\d+){0,2}|\d+(:\d+){0,2}|UNLIMITED|INFINITE)$")
PARTITION = re.compile(r"^[A-Za-z0-9_.,-]+$")
SWEEP_SCRIPT, MERGE_SCRIPT, JOB_LINES, LOG_DIR = "sweep.sbatch", "merge.sbatch", "jobs.txt", "slurm"
MAX_ARRAY_TASKS = 1000   # Slurm's default MaxArraySize is 1001: indices 0-1000
DEFAULT_CHUNK = 10   # jobs per array task: a native job takes about a second, a task's start-up more


class SlurmError(Exception):
    """sbatch is missing or refused a script: a runtime failure, exit 1."""


def check_options(a, out):
    """The --slurm flags alone make no sense, nor a chunk below 1, a --time Slurm does not read or
    a sweep directory an #SBATCH line cannot name."""
    if not a.slurm:
        given = [f for f, v in (("--submit", a.submit), ("--partition", a.partition), ("--time", a.time),
                                ("--slurm-chunk", a.slurm_chunk is not None)) if v]
        if given:
            raise UsageError(f"{given[0]} goes with --slurm (e.g. --slurm --slurm-chunk 10 --submit)")
        return
    if a.emit_jobs:
        raise UsageError("--slurm and --emit-jobs: one or the other (--slurm writes the jobs to DIR/jobs.txt)")
    if re.search(r"[\s%]", os.path.abspath(out)):   # an #SBATCH line ends at a blank; % is a file name pattern
        raise UsageError(f"--slurm: the sweep directory {os.path.abspath(out)} has a blank or a % in its path "
                         "(Slurm's --output cannot hold it): another -o DIR")
    if a.slurm_chunk is not None and a.slurm_chunk < 1:
        raise UsageError(f"--slurm-chunk {a.slurm_chunk}: at least 1 job per array task")
    if a.time is not None and not TIME_LIMIT.match(a.time):
        raise UsageError(f"--time {a.time}: not a Slurm time limit (e.g. 30, 2:00:00 or 1-12)")
    if a.partition is not None and not PARTITION.match(a.partition):
        raise UsageError(f"--partition {a.partition}: not a partition name (letters, digits, _ . -)")


def _jobs(n):
    return f"{n} job{'s' if n != 1 else ''}"


def _header(name, what, a, output):
    lines = ["#!/bin/bash", f"# alley sweep --slurm: {what}", f"#SBATCH --job-name={name}", f"#SBATCH --output={output}"]
    if a.partition:
        lines.append(f"#SBATCH --partition={a.partition}")
    if a.time:
        lines.append(f"#SBATCH --time={a.time}")
    return lines


def _write(path, text):
    """Whole or not at all: a script half-written is never left for sbatch."""
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.chmod(tmp, 0o755)
    os.replace(tmp, path)


def sweep_script(a, out, n_lines, chunk):
    tasks = math.ceil(n_lines / chunk)
    job_lines = shlex.quote(os.path.join(out, JOB_LINES))
    body = _header("alley-sweep", f"the {_jobs(n_lines)} of {JOB_LINES}, {chunk} per array task", a,
                   os.path.join(out, LOG_DIR, "task-%a.out")) + [
        f"#SBATCH --array=1-{tasks}",
        "#SBATCH --ntasks=1",
        "#SBATCH --cpus-per-task=1",
        "set -u",
        f"first=$(( (SLURM_ARRAY_TASK_ID - 1) * {chunk} + 1 ))",
        f"last=$(( first + {chunk} - 1 < {n_lines} ? first + {chunk} - 1 : {n_lines} ))",
        "failed=0",
        "while IFS= read -r -u 3 job; do",
        '  bash -c "$job" < /dev/null || failed=$(( failed + 1 ))',
        f'done 3< <(sed -n "${{first}},${{last}}p" {job_lines})',
        'echo "alley sweep: task $SLURM_ARRAY_TASK_ID (lines $first-$last of jobs.txt): $failed failed"',
        "exit $(( failed > 0 ))",
    ]
    return "\n".join(body) + "\n", tasks


def merge_script(a, out):
    sweep_py = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "alley_sweep.py"))
    body = _header("alley-sweep-merge", "the merge, once the job array has ended (exit 1: a job has no results)",
                   a, os.path.join(out, LOG_DIR, "merge.out")) + [
        "#SBATCH --ntasks=1",
        f"exec python3 {shlex.quote(sweep_py)} --merge {shlex.quote(out)}",
    ]
    return "\n".join(body) + "\n"


def write_scripts(a, out, lines):
    """DIR/jobs.txt, DIR/sweep.sbatch and DIR/merge.sbatch for these job lines (the paths in them
    absolute); returns the number of array tasks."""
    out = os.path.abspath(out)
    os.makedirs(os.path.join(out, LOG_DIR), exist_ok=True)
    _write(os.path.join(out, JOB_LINES), "".join(l + "\n" for l in lines))
    text, tasks = sweep_script(a, out, len(lines), a.slurm_chunk or DEFAULT_CHUNK)
    _write(os.path.join(out, SWEEP_SCRIPT), text)
    _write(os.path.join(out, MERGE_SCRIPT), merge_script(a, out))
    return tasks


def _sbatch(args):
    if not shutil.which("sbatch"):
        raise SlurmError("sbatch not found (Slurm's client commands, Debian slurm-client; or submit on the cluster's login node)")
    r = subprocess.run(["sbatch", "--parsable"] + args, capture_output=True, text=True)
    if r.returncode != 0:
        raise SlurmError(f"sbatch {' '.join(args)} failed ({r.returncode}): {r.stderr.strip()}")
    return r.stdout.strip().split(";")[0]   # "ID" or "ID;CLUSTER"


def run(a, out, lines):
    """--slurm: write the scripts, then print the sbatch commands or (--submit) submit them (the
    paths printed as the user gave DIR: they run from here)."""
    if not lines:
        print(f"alley sweep: every job of {out} has its results (--resume): nothing to submit")
        return 0
    tasks = write_scripts(a, out, lines)
    sweep_path, merge_path = os.path.join(out, SWEEP_SCRIPT), os.path.join(out, MERGE_SCRIPT)
    merged = os.path.join(out, LOG_DIR, "merge.out")
    print(f"alley sweep: {_jobs(len(lines))} as a Slurm array of {tasks} task{'s' if tasks != 1 else ''} "
          f"({a.slurm_chunk or DEFAULT_CHUNK} jobs per task): {sweep_path}, the merge: {merge_path}")
    if tasks > MAX_ARRAY_TASKS:
        print(f"alley sweep: note: {tasks} array tasks, more than Slurm's default MaxArraySize allows "
              f"({MAX_ARRAY_TASKS}): if sbatch refuses, a larger --slurm-chunk", file=sys.stderr)
    if not a.submit:
        print("submit with:")
        print(f"  id=$(sbatch --parsable {shlex.quote(sweep_path)})")
        print(f"  sbatch --dependency=afterany:${{id%%;*}} {shlex.quote(merge_path)}")
        print(f"the merged table then: {merged} (or ./alley sweep --merge {out})")
        return 0
    array_id = _sbatch([sweep_path])
    print(f"job array: {array_id}")
    try:
        merge_id = _sbatch([f"--dependency=afterany:{array_id}", merge_path])
    except SlurmError as e:
        raise SlurmError(f"{e} (the array {array_id} is submitted: merge by hand with ./alley sweep --merge {out})")
    print(f"merge job: {merge_id} (after {array_id}); the merged table then: {merged}")
    return 0
