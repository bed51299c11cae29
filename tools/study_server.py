"""Start or stop a PostgreSQL server that holds the Optuna studies of several machines.

    python -m tools.study_server start --dir pgdata                         # port 5432, every address
    python -m tools.study_server start --dir pgdata --port 5433 --listen 127.0.0.1
    python -m tools.study_server stop --dir pgdata

The first start makes a database cluster in --dir with PostgreSQL's initdb: one user and one
database, both named optuna, and a random password kept in --dir/password. A connection from
another machine is accepted only with that password (scram-sha-256). Later starts reuse the
cluster, so the studies outlive a restart of the server. Started as root, the server runs as the
`postgres` account, because PostgreSQL refuses to run as root; that account must be able to
reach --dir (a folder under /root, say, it cannot).

The last line printed by start is the --storage URL that every machine passes to tune.py.
Needs PostgreSQL's initdb and pg_ctl on PATH (Debian's package postgresql-15 puts them in
/usr/lib/postgresql/15/bin).
"""
import argparse
import os
import pwd
import secrets
import shutil
import socket
import subprocess
import sys

import psycopg2

from common import fail, positive_int

NAME = "optuna"  # the user and the database


def run_server_program(program, *args, log=None):
    """Run initdb or pg_ctl; as root, as the postgres account, since they refuse to run as root."""
    command = [shutil.which(program), *args]  # a full path: runuser may give the account another PATH
    if os.geteuid() == 0:
        command = ["runuser", "-u", "postgres", "--", *command]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        where = f"; the server's log is {log}" if log else ""
        fail(f"{program} failed: {(done.stderr or done.stdout).strip().splitlines()[-1]}{where}")


def make_cluster(folder):
    """initdb into folder/data, with the optuna user, its password, and password logins from anywhere."""
    os.makedirs(folder, mode=0o700, exist_ok=True)
    password_path = os.path.join(folder, "password")
    with open(os.open(password_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600), "w") as f:
        f.write(secrets.token_urlsafe(18))  # URL-safe, so it goes into the storage URL as it is
    if os.geteuid() == 0:
        account = pwd.getpwnam("postgres")
        for path in (folder, password_path):
            os.chown(path, account.pw_uid, account.pw_gid)
    run_server_program("initdb", "--pgdata", os.path.join(folder, "data"), "--username", NAME,
                       "--pwfile", password_path, "--auth", "scram-sha-256", "--encoding", "UTF8",
                       "--no-locale")
    # initdb lets in loopback only; the other machines of the cluster come over the network.
    with open(os.path.join(folder, "data", "pg_hba.conf"), "a") as f:
        f.write("host all all 0.0.0.0/0 scram-sha-256\nhost all all ::/0 scram-sha-256\n")


def start(folder, port, listen):
    """Start the server (making the cluster on first use); return the storage URL."""
    first_start = not os.path.exists(os.path.join(folder, "data"))
    if first_start:
        make_cluster(folder)
    # The socket goes into folder: the system's socket folder may not exist or be writable.
    log = os.path.join(folder, "server.log")
    run_server_program("pg_ctl", "--pgdata", os.path.join(folder, "data"), "--log", log, "--wait", "start",
                       "-o", f"-p {port} -c listen_addresses='{listen}' -k '{folder}'", log=log)
    with open(os.path.join(folder, "password")) as f:
        password = f.read()
    if first_start:
        connection = psycopg2.connect(host=folder, port=port, user=NAME, password=password, dbname="postgres")
        connection.autocommit = True  # CREATE DATABASE cannot run inside a transaction
        connection.cursor().execute(f"CREATE DATABASE {NAME}")
        connection.close()
    # Listening everywhere, the server is reached by this machine's name; else by its first address.
    host = socket.gethostname() if listen in ("*", "0.0.0.0", "::") else listen.split(",")[0]
    return f"postgresql+psycopg2://{NAME}:{password}@{host}:{port}/{NAME}"


def stop(folder):
    run_server_program("pg_ctl", "--pgdata", os.path.join(folder, "data"), "--mode", "fast", "--wait", "stop")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog=__doc__.split("\n\n", 1)[1])
    parser.add_argument("action", choices=["start", "stop"],
                        help="start the server (making the cluster on the first start) or stop it")
    parser.add_argument("--dir", required=True, help="folder of the database cluster (made on the first start)")
    parser.add_argument("--port", type=positive_int, default=5432, help="TCP port of the server (default: 5432)")
    parser.add_argument("--listen", default="*",
                        help="addresses the server listens on, comma-separated (default: *, every one)")
    args = parser.parse_args(argv)
    folder = os.path.abspath(args.dir)
    for program in ("initdb", "pg_ctl"):
        if shutil.which(program) is None:
            fail(f"{program} is not on PATH: install PostgreSQL (Debian: apt-get install postgresql-15) "
                 "and put its bin folder on PATH")
    if os.geteuid() == 0 and shutil.which("runuser") is None:
        fail("runuser (util-linux) is not on PATH; root needs it to run the server as the postgres account")
    if args.action == "start":
        url = start(folder, args.port, args.listen)
        print(f"server running on port {args.port}, data and log in {folder}")
        print("every machine runs: python tune.py --storage URL ..., with URL:")
        print(url)
    else:
        stop(folder)
        print(f"server stopped; the studies stay in {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
