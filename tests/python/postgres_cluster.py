"""A real PostgreSQL 15 cluster for the Python tests, started as tests/support/postgres_cluster.h
starts it for the C++ tests: initdb and pg_ctl in a temporary directory, as the unprivileged user
`nobody` when the tests run as root (PostgreSQL refuses to run as root), listening on a Unix
socket only, fsync off. start() raises RuntimeError with the server's log when the cluster cannot
start, which fails (never skips) the test; stop() always stops the server and removes the
directory, and may be called any number of times, also after a failed start.

The server programs are found in ROTORSTUDY_PG_BINDIR (tests/CMakeLists.txt passes the CMake
cache variable of the same name), by default /usr/lib/postgresql/15/bin.
"""

import os
import pathlib
import pwd
import shutil
import subprocess
import tempfile

DEFAULT_BINDIR = "/usr/lib/postgresql/15/bin"
SUPERUSER = "rotorstudy"


class PostgresCluster:
    def __init__(self, bindir=None):
        self.bindir = pathlib.Path(bindir or os.environ.get("ROTORSTUDY_PG_BINDIR") or
                                   DEFAULT_BINDIR)
        self.root = None
        self.data_dir = None
        self.socket_dir = None
        self.log = None
        self._user = None
        self._databases = 0
        self._started = False

    def _bin(self, program):
        return str(self.bindir / program)

    def _run(self, argv):
        """Runs a server program as the cluster's owner, output appended to command.log."""
        kwargs = {}
        if self._user is not None:
            kwargs = {"user": self._user.pw_uid, "group": self._user.pw_gid, "extra_groups": []}
        with open(self.root / "command.log", "a") as out:
            try:
                return subprocess.run(argv, stdout=out, stderr=subprocess.STDOUT,
                                      env=dict(os.environ, HOME=str(self.root)), timeout=120,
                                      **kwargs).returncode
            except (OSError, subprocess.SubprocessError) as e:
                out.write(f"{argv[0]}: {e}\n")
                return -1

    def read_log(self):
        text = ""
        for path in (self.log, self.root / "command.log"):
            if path is not None and path.exists():
                text += path.read_text(errors="replace")
        return text

    def start(self):
        self.root = pathlib.Path(tempfile.mkdtemp(prefix="rotorstudy-pg-py-"))
        self.data_dir = self.root / "data"
        self.socket_dir = self.root / "socket"
        self.log = self.root / "server.log"
        self.socket_dir.mkdir()
        if os.geteuid() == 0:
            try:
                self._user = pwd.getpwnam("nobody")
            except KeyError:
                raise RuntimeError("no user 'nobody' to run PostgreSQL as") from None
            for path in (self.root, self.socket_dir):
                os.chown(path, self._user.pw_uid, self._user.pw_gid)
            os.chmod(self.root, 0o755)
        if self._run([self._bin("initdb"), "-D", str(self.data_dir), "-U", SUPERUSER,
                      "--auth=trust", "-E", "UTF8", "--no-locale", "--no-sync"]) != 0:
            raise RuntimeError(f"initdb failed (is postgresql-15 installed? {self.bindir}):\n"
                               + self.read_log())
        options = (f"-c listen_addresses='' -k {self.socket_dir} -c fsync=off "
                   "-c synchronous_commit=off -c max_connections=100")
        # Marked started before pg_ctl returns: a start that times out may leave a server behind.
        self._started = True
        if self._run([self._bin("pg_ctl"), "-D", str(self.data_dir), "-l", str(self.log), "-o",
                      options, "-w", "-t", "60", "start"]) != 0:
            raise RuntimeError("pg_ctl start failed:\n" + self.read_log())

    def admin(self, sql, db="postgres"):
        """Runs SQL as the cluster's superuser through psql."""
        if self._run([self._bin("psql"), "-X", "-q", "-v", "ON_ERROR_STOP=1", "-h",
                      str(self.socket_dir), "-U", SUPERUSER, "-d", db, "-c", sql]) != 0:
            raise RuntimeError(f"test cluster: {sql} failed:\n" + self.read_log())

    def new_database(self):
        """A fresh, empty database; its libpq URI."""
        self._databases += 1
        name = f"t{os.getpid()}_{self._databases}"
        self.admin(f"CREATE DATABASE {name}")
        return self.uri(name)

    def uri(self, db):
        return f"postgresql://{SUPERUSER}@/{db}?host={self.socket_dir}"

    def stop(self):
        if self.root is None:
            return
        if self._started:
            self._run([self._bin("pg_ctl"), "-D", str(self.data_dir), "-m", "immediate", "-w",
                       "stop"])
            self._started = False
        shutil.rmtree(self.root, ignore_errors=True)
        self.root = None
