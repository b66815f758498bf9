"""A real single-node SLURM cluster on localhost, for tests (tests/test_slurm.py).

    cluster = LocalSlurm(workdir)       # workdir: a fresh temporary folder
    cluster.start()                     # munged, slurmctld, slurmd; waits for an idle node
    env = cluster.env()                 # os.environ + SLURM_CONF (+ the process marker)
    ... sbatch / srun / snakemake --executor slurm with env=env ...
    cluster.stop()                      # scancel, then every process it started is ended

Everything lives under ``workdir``: the generated slurm.conf (``SLURM_CONF`` points the clients
at it; while the cluster runs, ``/etc/slurm/slurm.conf`` is a symbolic link to it, because the
executor's job step drops ``SLURM_CONF`` before its inner ``srun``, so :meth:`start` refuses a
machine that has a slurm.conf of its own), the munge key, socket, pid, seed and log files, the
slurmctld state and slurmd spool folders, the daemon logs. The daemons run in the foreground as
children of this process (``munged -F``, ``slurmctld -D``, ``slurmd -D``), on free loopback
ports, with munge on its own socket (``AuthInfo=socket=...``), so a system munged or SLURM
on the machine is neither used nor disturbed.

Every process started here, and everything they start (slurmstepd, the job steps), carries
the environment variable ``SPHABLATE_LOCALSLURM=<unique id>``; :meth:`LocalSlurm.stop` ends
the processes carrying this cluster's id, and no other. It is registered with ``atexit`` as
well, so an interrupted test run does not leave daemons behind.

The configuration is the one documented in docs/cluster.md: no accounting database
(``AccountingStorageType=accounting_storage/none``, so ``sacct`` has nothing to report),
``MinJobAge=600`` so that ``squeue --states=all`` keeps finished jobs for 10 minutes, which
is what the Snakemake SLURM executor plugin reads with ``slurm-status-command: squeue``.
"""

from __future__ import annotations

import atexit
import os
import shutil
import signal
import socket
import subprocess
import time
import uuid
from pathlib import Path

MARK = "SPHABLATE_LOCALSLURM"
PACKAGES = ("slurm-wlm", "munge")
BINARIES = ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "srun", "squeue", "sinfo", "scontrol", "scancel")
PARTITION = "main"
MIN_JOB_AGE_S = 600
SYSTEM_CONF = Path("/etc/slurm/slurm.conf")


class SlurmUnavailable(RuntimeError):
    """SLURM cannot be had on this machine (the reason says why): a test skips on it."""


def _run(cmd, **kwargs):
    kwargs.setdefault("stdin", subprocess.DEVNULL)
    kwargs.setdefault("capture_output", True)
    kwargs.setdefault("text", True)
    return subprocess.run(cmd, **kwargs)


def missing_binaries() -> list[str]:
    return [name for name in BINARIES if shutil.which(name) is None and not Path("/usr/sbin", name).exists()]


def ensure_packages(log=print, timeout_s: float = 300) -> None:
    """Install Debian's slurm-wlm and munge when their programs are missing.

    Raises SlurmUnavailable (not root, no apt-get, no package access). Service start-up by the
    packages' maintainer scripts is refused while installing (a temporary policy-rc.d), so the
    install itself starts no daemon.
    """
    if not missing_binaries():
        return
    if os.geteuid() != 0:
        raise SlurmUnavailable(f"SLURM programs missing ({', '.join(missing_binaries())}) and not root, "
                               f"so cannot apt-get install {' '.join(PACKAGES)}")
    if shutil.which("apt-get") is None:
        raise SlurmUnavailable("SLURM programs missing and no apt-get to install them")
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    policy = Path("/usr/sbin/policy-rc.d")
    own_policy = not policy.exists()
    if own_policy:
        policy.write_text("#!/bin/sh\n# sphablate tests/slurm: no service starts during install\nexit 101\n")
        policy.chmod(0o755)
    try:
        t0 = time.monotonic()
        install = ["apt-get", "install", "-y", "-q", "--no-install-recommends", *PACKAGES]
        result = _run(install, env=env, timeout=timeout_s)
        if result.returncode != 0:
            log("apt-get install failed; apt-get update, then again")
            _run(["apt-get", "update", "-q"], env=env, timeout=timeout_s)
            result = _run(install, env=env, timeout=timeout_s)
        if result.returncode != 0:
            tail = "\n".join((result.stdout + result.stderr).strip().splitlines()[-5:])
            raise SlurmUnavailable(f"apt-get install {' '.join(PACKAGES)} failed (no package access?):\n{tail}")
        log(f"installed {' '.join(PACKAGES)} in {time.monotonic() - t0:.0f} s")
    except subprocess.TimeoutExpired as exc:
        raise SlurmUnavailable(f"apt-get did not finish in {timeout_s:.0f} s (no package access?)") from exc
    finally:
        if own_policy:
            policy.unlink(missing_ok=True)
    if missing_binaries():
        raise SlurmUnavailable(f"still missing after install: {', '.join(missing_binaries())}")


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _node_hardware() -> tuple[int, int]:
    """(CPUs, RealMemory MB) for slurm.conf: what slurmd itself sees, memory with 10 % headroom."""
    cpus, mem = os.cpu_count() or 1, None
    out = _run(["slurmd", "-C"]).stdout
    for item in out.split():
        key, _, value = item.partition("=")
        if key == "CPUs":
            cpus = int(value)
        elif key == "RealMemory":
            mem = int(value)
    if mem is None:
        mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2**20
    return cpus, int(mem * 0.9)


def _environ_has(pid: int, needle: bytes) -> bool:
    try:
        return needle in Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    except OSError:
        return False


class LocalSlurm:
    """munged + slurmctld + slurmd for this host, all state under ``workdir``."""

    def __init__(self, workdir: str | os.PathLike, log=print):
        self.dir = Path(workdir).resolve()
        self.log = log
        self.id = uuid.uuid4().hex[:12]
        self.procs: dict[str, subprocess.Popen] = {}
        self.host = socket.gethostname().split(".")[0]
        self.conf = self.dir / "etc" / "slurm.conf"
        self.munge_socket = self.dir / "munge" / "munge.socket"
        self.cpus, self.real_memory_mb = 1, 1000
        self._stopped = False
        self._linked = False

    # ------------------------------------------------------------------ set-up
    def env(self) -> dict:
        """The environment for SLURM clients (and Snakemake) talking to this cluster."""
        return {**os.environ, "SLURM_CONF": str(self.conf), MARK: self.id}

    def write_config(self) -> None:
        d = self.dir
        for sub in ("etc", "munge", "state", "spool", "log", "run"):
            (d / sub).mkdir(parents=True, exist_ok=True)
        (d / "munge").chmod(0o700)
        self.cpus, self.real_memory_mb = _node_hardware()
        ctld_port, slurmd_port = _free_port(), _free_port()
        self.conf.write_text(f"""\
# Generated by tests/slurm/localslurm.py: a single-node cluster on {self.host} (loopback only).
ClusterName=sphablate-test
SlurmctldHost={self.host}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={self.munge_socket}
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool/slurmd-%n
SlurmctldPidFile={d}/run/slurmctld.pid
SlurmdPidFile={d}/run/slurmd-%n.pid
SlurmctldLogFile={d}/log/slurmctld.log
SlurmdLogFile={d}/log/slurmd-%n.log
SlurmctldDebug=info
SlurmdDebug=info
# no cgroups in a container: process groups track jobs, no task binding or affinity
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
# no slurmdbd: sacct reports nothing, job states come from slurmctld (squeue)
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# finished jobs stay visible to `squeue --states=all` for 10 min: the executor plugin's
# status command (squeue) must see each job's end state, its longest poll interval is 180 s
MinJobAge={MIN_JOB_AGE_S}
# CPUs and memory are scheduled (cpus-per-task = Snakemake threads, mem = mem_mb)
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2
ReturnToService=2
SlurmdTimeout=300
InactiveLimit=0
KillWait=5
MpiDefault=none
NodeName={self.host} NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={self.real_memory_mb} State=UNKNOWN
PartitionName={PARTITION} Nodes={self.host} Default=YES MaxTime=INFINITE State=UP
""")

    def _spawn(self, name: str, cmd: list[str]) -> None:
        out = open(self.dir / "log" / f"{name}.stdout", "w")
        env = {**os.environ, "SLURM_CONF": str(self.conf), MARK: self.id}
        self.procs[name] = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT,
                                            env=env, start_new_session=True)
        out.close()

    def _check_alive(self) -> None:
        for name, proc in self.procs.items():
            if proc.poll() is not None:
                raise RuntimeError(f"{name} exited with {proc.returncode}:\n{self.logs()}")

    def start(self, timeout_s: float = 60) -> None:
        """Start munged, slurmctld and slurmd; return once the node is idle."""
        if missing_binaries():
            raise SlurmUnavailable(f"SLURM programs missing: {', '.join(missing_binaries())}")
        if os.geteuid() != 0:
            raise SlurmUnavailable("not root: slurmd must run as root to start job steps")
        if SYSTEM_CONF.is_symlink() and not SYSTEM_CONF.exists():
            SYSTEM_CONF.unlink()  # left by a test cluster that was killed outright (its folder is gone)
        if SYSTEM_CONF.exists() or SYSTEM_CONF.is_symlink():
            raise SlurmUnavailable(f"{SYSTEM_CONF} exists: this machine has a SLURM of its own, left alone")
        atexit.register(self.stop)
        self.write_config()
        # The jobstep plugin drops every SLURM_* variable (SLURM_CONF too) before its inner
        # `srun`, which then reads the default path: link it to this cluster's file for the test.
        SYSTEM_CONF.parent.mkdir(parents=True, exist_ok=True)
        SYSTEM_CONF.symlink_to(self.conf)
        self._linked = True
        m = self.dir / "munge"
        key = m / "munge.key"
        result = _run(["mungekey", "--create", f"--keyfile={key}", "--bits=1024"])
        if result.returncode != 0:  # older munge: any 1 KiB of random bytes is a key
            key.write_bytes(os.urandom(1024))
        key.chmod(0o600)
        self._spawn("munged", ["munged", "--foreground", "--force", f"--socket={self.munge_socket}",
                               f"--key-file={key}", f"--pid-file={m}/munged.pid", f"--seed-file={m}/munged.seed",
                               f"--log-file={self.dir}/log/munged.log"])
        self._wait(lambda: self.munge_socket.exists(), timeout_s, "munged socket")
        self._spawn("slurmctld", ["slurmctld", "-D", "-i", "-f", str(self.conf)])
        self._wait(lambda: _run(["scontrol", "ping"], env=self.env()).stdout.count("UP") > 0, timeout_s,
                   "slurmctld to answer scontrol ping")
        self._spawn("slurmd", ["slurmd", "-D", "-N", self.host, "-f", str(self.conf)])
        self._wait(self._node_idle, timeout_s, "the node to become idle")
        self.log(f"local SLURM up: node {self.host}, {self.cpus} CPUs, {self.real_memory_mb} MB, "
                 f"partition {PARTITION}, SLURM_CONF={self.conf}")

    def _node_idle(self) -> bool:
        out = _run(["sinfo", "-h", "-N", "-o", "%T"], env=self.env()).stdout.split()
        return bool(out) and all(state.rstrip("*") == "idle" for state in out)

    def _wait(self, ready, timeout_s: float, what: str) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self._check_alive()
            if ready():
                return
            time.sleep(0.5)
        raise RuntimeError(f"timed out after {timeout_s:.0f} s waiting for {what}:\n{self.logs()}")

    # ------------------------------------------------------------------ tear-down
    def marked_pids(self) -> list[int]:
        """Processes carrying this cluster's id (the daemons and everything they started)."""
        needle = f"{MARK}={self.id}".encode()
        own = os.getpid()
        return [int(p.name) for p in Path("/proc").iterdir()
                if p.name.isdigit() and int(p.name) != own and _environ_has(int(p.name), needle)]

    def stop(self) -> None:
        """Cancel every job, end the daemons and every process they started. Idempotent."""
        if self._stopped:
            return
        self._stopped = True
        if self.procs.get("slurmctld") and self.procs["slurmctld"].poll() is None:
            _run(["scancel", "--full", "--user=root"], env=self.env(), timeout=30)
        for name in ("slurmd", "slurmctld", "munged"):
            proc = self.procs.get(name)
            if proc is None or proc.poll() is not None:
                continue
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=10)
        # slurmstepd and job steps outlive slurmd: end whatever still carries our id
        for sig, pause in ((signal.SIGTERM, 2.0), (signal.SIGKILL, 1.0)):
            pids = self.marked_pids()
            for pid in pids:
                try:
                    os.kill(pid, sig)
                except ProcessLookupError:
                    pass
            if pids:
                time.sleep(pause)
        if self._linked and SYSTEM_CONF.is_symlink() and Path(os.readlink(SYSTEM_CONF)) == self.conf:
            SYSTEM_CONF.unlink()
        self._linked = False
        left = self.marked_pids()
        if left:
            self.log(f"LocalSlurm.stop: processes still alive: {left}")
        try:
            atexit.unregister(self.stop)
        except Exception:
            pass

    def logs(self, lines: int = 30) -> str:
        parts = []
        for path in sorted((self.dir / "log").glob("*")):
            text = path.read_text(errors="replace").strip().splitlines()[-lines:]
            parts.append(f"--- {path.name}\n" + "\n".join(text))
        return "\n".join(parts)
