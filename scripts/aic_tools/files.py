"""The temporary-file protocol every file the sweep writes goes through, as aic-sim and
aic-batch write theirs: a file is written whole to `PATH.tmp-<pid>.<tid>@<host>` beside it, then
renamed over PATH; a temporary whose process has ended (killed with SIGKILL) is removed by the
next writer of PATH, or by a resume. Also: reading JSON, the time stamps, and telling a full
disk from other write errors."""

import datetime
import errno
import json
import os
import socket
import threading

# A full disk (or quota) stops the sweep: every later run would fail the same way, each after
# integrating for its whole duration. The operating system's words, as aic-sim reports them.
DISK_FULL_ERRNOS = (errno.ENOSPC, errno.EDQUOT)
DISK_FULL_REASONS = tuple(os.strerror(e)[0].lower() + os.strerror(e)[1:]
                          for e in DISK_FULL_ERRNOS)


def is_disk_full(error):
    """True for an OSError of a full disk or quota, or a message that says so."""
    if isinstance(error, OSError):
        return error.errno in DISK_FULL_ERRNOS
    return any(reason in str(error) for reason in DISK_FULL_REASONS)


def host_name():
    """This machine's name as it appears in temporary file names (as aic-sim writes it)."""
    return (socket.gethostname() or "localhost").replace("/", "_").replace("@", "_")


def temporary_path(path):
    """`PATH.tmp-<pid>.<tid>@<host>`: the temporary file this thread writes before renaming it
    (tid: the operating system's thread id)."""
    return f"{path}.tmp-{os.getpid()}.{threading.get_native_id()}@{host_name()}"


def process_ended(pid):
    """True when no process `pid` runs: it does not exist, or it is a zombie (it has exited and
    waits for its parent to reap it)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # it exists, as another user's process
        pass
    try:
        with open(f"/proc/{pid}/stat", encoding="utf-8", errors="replace") as stream:
            return stream.read().rsplit(")", 1)[1].split()[0] == "Z"
    except (OSError, IndexError):
        return False


def temporary_owner(path, entry, host=None):
    """The pid of the process that wrote `entry` (a file name) as a temporary of `path`, when it
    is one of this host: `PATH.tmp-<pid>.<tid>@<host>`, or one of the older forms
    `PATH.tmp-<pid>@<host>`, `PATH.tmp-<pid>.<tid>` and `PATH.tmp-<pid>` (no host: taken as
    this one's). None for any other name, or another host's temporary."""
    prefix = os.path.basename(path) + ".tmp-"
    if not entry.startswith(prefix):
        return None
    ids, at, entry_host = entry[len(prefix):].partition("@")
    if at and entry_host != (host or host_name()):
        return None
    pid, dot, tid = ids.partition(".")
    if dot and not (tid.isdigit() and len(tid) <= 9):
        return None
    if not (pid.isdigit() and len(pid) <= 9) or int(pid) <= 0:
        return None
    return int(pid)


def remove_abandoned_temporaries(path):
    """Removes the temporaries of `path` (every form temporary_owner knows) of this host whose
    process no longer runs: left by a process killed with SIGKILL. A live process's file, or
    another host's, is never touched. Returns the paths removed."""
    folder = os.path.dirname(path)
    host = host_name()
    removed = []
    try:
        entries = os.listdir(folder or ".")
    except OSError:
        return removed
    for entry in entries:
        pid = temporary_owner(path, entry, host)
        if pid is None or pid == os.getpid() or not process_ended(pid):
            continue
        candidate = os.path.join(folder, entry)
        if os.path.islink(candidate) or not os.path.isfile(candidate):
            continue
        try:
            os.unlink(candidate)
            removed.append(candidate)
        except FileNotFoundError:
            pass
    return removed


def atomic_write(path, text, durable=True, mode="w"):
    """Writes `text` (str, or bytes with mode="wb") to `path` through its temporary file, fsync
    and a rename: `path` holds either its previous content or all of `text`, whatever happens
    (a full disk, SIGKILL, a power cut). Temporaries of killed writers are removed first.

    durable=False leaves out the two fsyncs (a few ms each): `path` still never holds part of
    `text` while the machine runs, but after a power cut it may be empty or missing. Only for
    files that the next sweep writes again when they are not what it expects (a run's
    scenario.yaml, compared with the resolved scenario by every plan) or that live no longer
    than the sweep (the points file of aic-batch). What a resume trusts, plan.json, sweep.yaml,
    result.json and results.csv, stays durable."""
    remove_abandoned_temporaries(path)
    tmp = temporary_path(path)
    try:
        with open(tmp, mode, **({} if "b" in mode else {"encoding": "utf-8", "newline": ""})) \
                as stream:
            if callable(text):
                text(stream)
            else:
                stream.write(text)
            if durable:
                stream.flush()
                os.fsync(stream.fileno())
        os.replace(tmp, path)
    except BaseException as error:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(error, OSError) and error.errno is not None:
            raise OSError(error.errno, error.strerror, path) from None  # name the real file
        raise
    if not durable:
        return
    try:  # the rename itself survives a power cut once the folder is synced
        folder = os.open(os.path.dirname(path) or ".", os.O_RDONLY)
        try:
            os.fsync(folder)
        finally:
            os.close(folder)
    except OSError:
        pass


def read_json(path):
    try:
        with open(path, encoding="utf-8") as stream:
            return json.load(stream)
    except (OSError, ValueError):
        return None


def utc_now():
    """The time now as aic-batch and aic-sim write it (io::utc_now): 2026-01-31T12:00:00Z."""
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
