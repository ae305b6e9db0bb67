"""The one safe way hrc writes and reads the files a user names (every layer goes through it).

Writing (:func:`write_bytes`, :func:`write_text`): the data goes to a new temporary file in the
target's folder — created exclusively (``O_EXCL``, never through a symlink), named
``.hrc-tmp.<pid>.<name>.<random>`` — is flushed to disk (``fsync``) and renamed over the target
in one step, so a reader sees the old file or the new one, never half of one. A target that
exists and is not a regular file is refused with a :class:`~hrc.errors.FileError` (exit 2): a
device, a FIFO, a socket, a directory, and a **symlink** (renaming would replace the link
itself, writing through it would change a file elsewhere: neither is what the user meant, so
they are asked to name the real file). Two names are accepted by design without replacing
anything: ``/dev/null`` (the data is discarded) and, where the caller allows it, ``-`` (standard
output). A write that fails (a full disk, a read-only folder) removes its temporary file, keeps
the old target intact and raises a :class:`~hrc.errors.FileError` that says why. Temporary files
left by a writer that was killed are removed by the next write into the same folder, once their
writer's process is gone.

Streams (:func:`open_stream`, for the event log) are opened in place like a shell's ``>``: a
regular file is truncated, a pipe, a FIFO or a terminal written to (nothing is replaced).

Reading (:func:`read_bytes`): at most ``cap`` bytes are read (``cap + 1`` to tell "too big"),
whatever ``stat`` says; the file is opened non-blocking and its type checked with ``fstat``
before any read, so a device (``/dev/zero``), a FIFO, a directory or a file of ``/proc`` or
``/sys`` is refused at once instead of read forever or hung on. ::

    write_text("report.json", text)          # atomic; '/dev/null' discards
    data = read_bytes("tree.yaml", cap=1_000_000)
"""

from __future__ import annotations

import errno
import os
import re
import stat
import sys
import tempfile
from pathlib import Path
from typing import IO

from hrc.errors import FileError

#: The prefix of the temporary files of :func:`write_bytes` (hidden, recognisable, pid inside).
TEMP_PREFIX = ".hrc-tmp."
DEVNULL = "/dev/null"
_VIRTUAL_ROOTS = ("/proc", "/sys")


#: How a file that is not a regular file is named in messages, by its type test.
_KINDS = (
    (stat.S_ISLNK, "a symlink"),
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _why(exc: OSError) -> str:
    return exc.strerror or str(exc) or type(exc).__name__


def beside(file: str, name: str | Path) -> Path:
    """The path of ``name`` as a file named in ``file`` means it: relative to ``file``'s folder
    (an absolute ``name`` as it is; a ``file`` that is no path, like ``<string>``, is in the
    working folder). Every file a tree names is found this way, so that a tree runs the same
    from any working folder::

        beside("trees/demo.yaml", "people/alice.yaml")   # Path('trees/people/alice.yaml')
    """
    path = Path(name)
    if path.is_absolute() or not file or file.startswith("<"):
        return path
    return Path(file).parent / path


def is_devnull(path: str | Path) -> bool:
    """``path`` names the null device (``/dev/null`` itself, not a copy of its name elsewhere)."""
    try:
        here, null = os.stat(path), os.stat(DEVNULL)
    except OSError:
        return False
    return stat.S_ISCHR(here.st_mode) and (here.st_rdev, here.st_ino) == (null.st_rdev, null.st_ino)


def writable_target(path: str | Path, what: str = "file", dash: bool = False) -> Path | None:
    """Refuse a target :func:`write_bytes` would refuse, before the work that produces its data;
    None for ``/dev/null`` (and ``-`` with ``dash``), which are accepted without a file."""
    if (dash and str(path) == "-") or (str(path) != "" and is_devnull(path)):
        return None
    target = check_target(path, what)
    if not os.access(target.parent, os.W_OK):
        raise FileError(f"cannot write {target}: folder {target.parent} is not writable")
    return target


def check_target(path: str | Path, what: str = "file") -> Path:
    """``path`` as a Path after refusing an empty name and an existing non-regular target."""
    if str(path) == "":
        raise FileError(f"cannot write the {what}: the file name is empty")
    target = Path(path)
    try:
        mode = os.lstat(target).st_mode
    except FileNotFoundError:
        if not target.parent.is_dir():
            raise FileError(f"cannot write {target}: folder {target.parent} does not exist") from None
        return target
    except OSError as exc:
        raise FileError(f"cannot write {target}: {_why(exc)}") from None
    if not stat.S_ISREG(mode):
        raise FileError(
            f"cannot write {target}: it is {_kind(mode)}, not a regular file; refused"
            + (" (name the file it points to)" if stat.S_ISLNK(mode) else "")
        )
    return target


#: The name of one of :func:`write_bytes`' temporary files: the prefix, the writer's pid, at most
#: 64 characters of the target's name and mkstemp's 8 random characters.
_TEMP_NAME = re.compile(re.escape(TEMP_PREFIX) + r"([1-9][0-9]{0,9})\..{0,64}\.[a-z0-9_]{8}", re.DOTALL)
_PID_MAX = 2**22  # Linux's largest pid_max (PID_MAX_LIMIT); a larger number is no writer's pid


def _writer_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (OSError, OverflowError, ValueError):  # it exists and we may not signal it, or it is no pid
        return True
    return True


def clean_litter(folder: str | Path) -> list[str]:
    """Remove the temporary files in ``folder`` whose writer process is gone; returns their names.

    Only names of this writer's own making are touched (:data:`_TEMP_NAME`, a pid up to the
    system's largest); any other name, however it starts, is left alone::

        clean_litter("profiles/alice")   # e.g. ['.hrc-tmp.4242.report.json.k2j4_x9a']
    """
    removed: list[str] = []
    try:
        names = os.listdir(folder)
    except OSError:
        return removed
    for name in names:
        match = _TEMP_NAME.fullmatch(name)
        if match is None or int(match.group(1)) > _PID_MAX or _writer_alive(int(match.group(1))):
            continue
        path = os.path.join(folder, name)
        try:
            if stat.S_ISREG(os.lstat(path).st_mode) or stat.S_ISLNK(os.lstat(path).st_mode):
                os.unlink(path)
                removed.append(name)
        except OSError:
            pass
    return removed


def fsync_folder(folder: str | Path) -> None:
    """Flush a folder's entries (a rename in it) to disk, where the platform allows it."""
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def write_temp(folder: Path, data: bytes, prefix: str) -> Path:
    """Write ``data`` to a new file ``folder/<prefix><random>`` (exclusive, fsynced); its path.

    On failure the file is removed and a :class:`FileError` raised.
    """
    try:
        fd, name = tempfile.mkstemp(prefix=prefix, dir=folder)  # O_EXCL | O_NOFOLLOW, mode 0600
    except OSError as exc:
        raise FileError(f"cannot write in {folder}: {_why(exc)}") from None
    try:
        try:
            view = memoryview(data)
            while view:
                written = os.write(fd, view)
                view = view[written:]
            os.fsync(fd)
        finally:
            os.close(fd)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(name, 0o666 & ~umask)  # the mode a plain open() would have given
    except OSError as exc:
        _unlink_quietly(name)
        raise FileError(f"cannot write in {folder}: {_why(exc)}") from None
    except BaseException:
        _unlink_quietly(name)
        raise
    return Path(name)


def _unlink_quietly(name: str | Path) -> None:
    try:
        os.unlink(name)
    except OSError:
        pass


def write_bytes(path: str | Path, data: bytes, *, what: str = "file", dash: bool = False) -> None:
    """Replace ``path`` with ``data`` atomically (see the module docstring).

    ``/dev/null`` discards the data; with ``dash``, ``-`` writes it to standard output.
    """
    if dash and str(path) == "-":
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
        return
    if str(path) != "" and is_devnull(path):
        return
    target = check_target(path, what)
    folder = target.parent
    clean_litter(folder)
    tmp = write_temp(folder, data, f"{TEMP_PREFIX}{os.getpid()}.{target.name[:64]}.")
    try:
        check_target(target, what)  # still not a symlink or device planted meanwhile
        os.replace(tmp, target)
    except OSError as exc:
        _unlink_quietly(tmp)
        raise FileError(f"cannot write {target}: {_why(exc)}") from None
    except BaseException:
        _unlink_quietly(tmp)
        raise
    fsync_folder(folder)


def write_text(path: str | Path, text: str, *, what: str = "file", dash: bool = False) -> None:
    """:func:`write_bytes` of ``text`` in UTF-8."""
    write_bytes(path, text.encode("utf-8"), what=what, dash=dash)


def open_stream(path: str | Path, what: str = "file") -> IO[str]:
    """Open ``path`` for text written as it comes (the event log), as a shell's ``>`` would: a
    regular file is truncated in place; a pipe, a FIFO with a reader, a terminal or another
    character device (``/dev/null``, ``/dev/stdout``) is written to; ``-`` is standard output.
    Nothing is replaced, so a symlink is followed. A directory, a block device, a socket or a
    FIFO nobody reads (opened non-blocking: no hang) is refused with a :class:`FileError`."""
    if str(path) == "-":
        return open(os.dup(sys.stdout.fileno()), "w", encoding="utf-8")
    if str(path) == "":
        raise FileError(f"cannot write the {what}: the file name is empty")
    flags = os.O_WRONLY | os.O_CREAT | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags, 0o666)
    except OSError as exc:
        why = "it is a FIFO nobody reads" if exc.errno == errno.ENXIO else _why(exc)
        raise FileError(f"cannot write {path}: {why}") from None
    try:
        mode = os.fstat(fd).st_mode
        if not (stat.S_ISREG(mode) or stat.S_ISFIFO(mode) or stat.S_ISCHR(mode)):
            raise FileError(f"cannot write {path}: it is {_kind(mode)}; refused")
        os.set_blocking(fd, True)
        if stat.S_ISREG(mode):
            os.ftruncate(fd, 0)
    except OSError as exc:
        os.close(fd)
        raise FileError(f"cannot write {path}: {_why(exc)}") from None
    except BaseException:
        os.close(fd)
        raise
    return open(fd, "w", encoding="utf-8")


def cut_to_last_line(stream: IO[str]) -> bool:
    """After a write to ``stream`` failed (a full disk), end its file after the last whole line,
    and send whatever the stream still holds to ``/dev/null``: a reader of the file never finds
    half a line. True when the stream is a regular file and was cut; a pipe or terminal is left as
    it is (what was sent there is gone).

    ::

        try:
            log.write(line)
        except OSError:
            cut_to_last_line(log)   # the file ends with a whole line, or is empty
    """
    try:
        fd = stream.fileno()
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return False
        end = os.fstat(fd).st_size
        reader = os.open(f"/proc/self/fd/{fd}", os.O_RDONLY)  # the log was opened write-only
        try:
            while end > 0:  # back from the end, a block at a time, to the last line break
                start = max(0, end - 65536)
                block = os.pread(reader, end - start, start)
                at = block.rfind(b"\n")
                if at >= 0:
                    end = start + at + 1
                    break
                end = start
        finally:
            os.close(reader)
        os.ftruncate(fd, end)
        devnull = os.open(DEVNULL, os.O_WRONLY)
        try:
            os.dup2(devnull, fd)  # the stream's buffered rest, flushed at its close, goes nowhere
        finally:
            os.close(devnull)
    except (OSError, ValueError, AttributeError):  # no file under it, or it is closed
        return False
    return True


def close_stream(stream: IO[str]) -> str | None:
    """Flush and close a stream of :func:`open_stream`; a flush that fails (a buffered log meets a
    full disk only here) cuts the file back to its last whole line (:func:`cut_to_last_line`).
    Returns why it failed (``OSError: [Errno 28] ...``), or None."""
    why = None
    try:
        stream.flush()
    except (OSError, ValueError) as exc:
        why = f"{type(exc).__name__}: {exc}"
        cut_to_last_line(stream)
    try:
        stream.close()
    except (OSError, ValueError) as exc:
        why = why or f"{type(exc).__name__}: {exc}"
    return why


def _virtual(fd: int, path: str | Path) -> bool:
    """The open file is on ``/proc`` or ``/sys`` (their 'regular' files have no true size)."""
    dev = os.fstat(fd).st_dev
    for root in _VIRTUAL_ROOTS:
        try:
            if os.stat(root).st_dev == dev:
                return True
        except OSError:
            continue
    real = os.path.realpath(path)
    return any(real == root or real.startswith(root + "/") for root in _VIRTUAL_ROOTS)


def read_bytes(path: str | Path, cap: int, what: str = "file", *, follow: bool = True) -> bytes:
    """The contents of ``path``, at most ``cap`` bytes; a :class:`FileError` for a file over
    ``cap``, one that cannot be opened, or one that is not a regular file on a real file system
    (with ``follow=False``, a symlink too: what this writer keeps, it never keeps as a link)."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    if not follow:
        flags |= getattr(os, "O_NOFOLLOW", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        if not follow and exc.errno == errno.ELOOP and os.path.islink(path):
            raise FileError(f"cannot read {path}: it is a symlink, not a regular file; refused") from None
        raise FileError(f"cannot read {path}: {_why(exc)}") from None
    try:
        info = os.fstat(fd)
        mode = info.st_mode
        if not stat.S_ISREG(mode):
            raise FileError(f"cannot read {path}: it is {_kind(mode)}, not a regular file; refused")
        if _virtual(fd, path):
            raise FileError(f"cannot read {path}: a file of /proc or /sys is not a {what}; refused")
        os.set_blocking(fd, True)
        chunks, size = [], 0
        while size <= cap:
            chunk = os.read(fd, min(1 << 20, cap + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise FileError(f"cannot read {path}: {_why(exc)}") from None
    finally:
        os.close(fd)
    if size > cap:  # the size stat gives is only for the message: the cap is what was read
        raise FileError(f"{path}: file is {max(size, info.st_size)} bytes, larger than {cap}; refused")
    return b"".join(chunks)
