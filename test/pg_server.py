# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
"""A throw-away PostgreSQL server for the tests: ``initdb`` into a temporary folder, ``pg_ctl
start`` on a Unix socket only (no TCP port is opened), stopped and removed on exit.

PostgreSQL refuses to run as root, so as root the server runs as the ``postgres`` user
(``runuser``); as anyone else it runs as that user. ``find_binaries()`` says why there is
no server when it cannot make one, and the caller skips with that reason.
"""
import contextlib
import glob
import os
import pathlib
import pwd
import shutil
import subprocess
import tempfile

SERVER_USER = "postgres"


def find_binaries():
    """``(bin_dir, None)`` or ``(None, reason)``."""
    found = shutil.which("pg_ctl")
    if found:
        bin_dir = pathlib.Path(os.path.realpath(found)).parent
    else:
        dirs = sorted(glob.glob("/usr/lib/postgresql/*/bin"))
        if not dirs:
            return None, "no PostgreSQL server binaries (pg_ctl) on PATH or /usr/lib/postgresql"
        bin_dir = pathlib.Path(dirs[-1])
    for exe in ("initdb", "pg_ctl", "postgres"):
        if not (bin_dir / exe).is_file():
            return None, f"{bin_dir} has no {exe}"
    if os.geteuid() == 0:
        try:
            pwd.getpwnam(SERVER_USER)
        except KeyError:
            return None, f"running as root and no {SERVER_USER!r} user to run the server as"
        if not shutil.which("runuser"):
            return None, "running as root and no runuser to drop to the postgres user"
    return bin_dir, None


def _as_server(cmd):
    return (["runuser", "-u", SERVER_USER, "--"] + cmd) if os.geteuid() == 0 else cmd


@contextlib.contextmanager
def server(port=5433):
    """Yield a SQLAlchemy URL (psycopg 3) of a fresh server's ``postgres`` database."""
    bin_dir, why = find_binaries()
    if bin_dir is None:
        raise RuntimeError(why)
    root = pathlib.Path(tempfile.mkdtemp(prefix="adrc-pg-"))
    data, sock = root / "data", root / "sock"
    sock.mkdir()
    if os.geteuid() == 0:
        ent = pwd.getpwnam(SERVER_USER)
        for p in (root, sock):
            os.chown(p, ent.pw_uid, ent.pw_gid)
    run = dict(check=True, capture_output=True, text=True, timeout=120)
    try:
        subprocess.run(_as_server([str(bin_dir / "initdb"), "-D", str(data), "-A", "trust",
                                   "-U", SERVER_USER, "--no-sync"]), **run)
        opts = f"-c listen_addresses='' -k {sock} -p {port} -c fsync=off"
        subprocess.run(_as_server([str(bin_dir / "pg_ctl"), "-D", str(data), "-o", opts,
                                   "-l", str(root / "server.log"), "-w", "start"]), **run)
        try:
            yield f"postgresql+psycopg://{SERVER_USER}@/postgres?host={sock}&port={port}"
        finally:
            subprocess.run(_as_server([str(bin_dir / "pg_ctl"), "-D", str(data), "-m", "fast",
                                       "-w", "stop"]), capture_output=True, timeout=120)
    except subprocess.CalledProcessError as exc:
        log = root / "server.log"
        tail = log.read_text()[-2000:] if log.exists() else ""
        raise RuntimeError(f"{exc.cmd[-1]} failed: {exc.stderr.strip()} {tail}") from None
    finally:
        shutil.rmtree(root, ignore_errors=True)


def main(argv):
    """``python test/pg_server.py [--port N] -- CMD ...``: run CMD with ``PG_URL`` set to a
    throw-away server's URL (by hand: two ``tune`` processes on one study, as two machines)."""
    import sys
    port = 5433
    if argv[:1] == ["--port"]:
        port, argv = int(argv[1]), argv[2:]
    if argv[:1] == ["--"]:
        argv = argv[1:]
    if not argv:
        print("usage: python test/pg_server.py [--port N] -- CMD ...", file=sys.stderr)
        return 2
    with server(port) as url:
        return subprocess.run(argv, env=dict(os.environ, PG_URL=url)).returncode


if __name__ == "__main__":
    import sys
    sys.exit(main(sys.argv[1:]))
