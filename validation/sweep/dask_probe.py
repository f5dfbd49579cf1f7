"""Is a Dask scheduler at this address? A bounded check made before any Dask client connects.

A Dask client trusts its peer: it takes the first 8 bytes a server sends for the length of a
message and allocates that much (garbage bytes ask for exabytes), and it waits without bound on a
server that accepts the connection and says nothing (an HTTP server, e.g. the dashboard, waits
for a request). :func:`probe_scheduler` speaks the same protocol itself, every wait bounded by one
deadline and every length bounded before anything is allocated:

1. connect (the name resolved in a thread, so that the deadline holds for it too), then, for a
   ``tls://`` address, the TLS handshake with the client context of Dask's configuration;
2. read the peer's handshake: a Dask server sends it as soon as it accepts a connection
   (``distributed.comm.core.Listener.on_connection``), a message whose only frame is a msgpack
   dict with its "pickle-protocol", "python" and "compression"; send ours;
3. call ``identity``: a scheduler answers a dict with "type" "Scheduler"; say ``close``.

A message on the wire (``distributed.comm.tcp.TCP.read``): 8 bytes, the length L of what follows
(unsigned, the machine's byte order, as Dask writes it); then 8 bytes, the number of frames n, and
n × 8 bytes, their lengths; then the frames. A peer that never speaks is asked for HTTP (only once
it has shown it is not Dask), so that the message can say what it is. Everything here is
stdlib and msgpack (a dependency of distributed); ``distributed`` is imported for TLS only.
"""

from __future__ import annotations

import pickle
import re
import socket
import ssl
import struct
import sys
import threading
import time

CONNECT_TIMEOUT_S = 5.0  # connection, handshake and identity together [s]
HTTP_PROBE_S = 1.0  # after that, what a silent peer answers to an HTTP request [s]
MAX_HANDSHAKE_BYTES = 64 * 1024  # a Dask handshake is ~70 bytes
MAX_REPLY_BYTES = 64 * 1024 * 1024  # an identity reply grows by ~0.3 kB a worker
MAX_FRAMES = 64

_ADDRESS = re.compile(r"^(tcp|tls)://(\[[0-9A-Fa-f:.]+\]|[^\s:/\[\]]+):(\d{1,5})$")
_Q = struct.Struct("Q")


def parse_address(address, name: str = "scheduler") -> tuple[str, str, int]:
    """(scheme, host, port) of 'tcp://host:port' or 'tls://host:port' ('[::1]' for IPv6);
    ValueError naming ``name`` otherwise."""
    m = _ADDRESS.match(address) if isinstance(address, str) else None
    if m is None or not 1 <= int(m.group(3)) <= 65535:
        raise ValueError(f"{name} = {address!r}: must be a Dask scheduler address 'tcp://host:port' or "
                         "'tls://host:port', port 1-65535")
    return m.group(1), m.group(2).strip("[]"), int(m.group(3))


class _Refused(Exception):
    """What the peer did instead of speaking as a Dask scheduler (the end of the message)."""


def probe_scheduler(address: str, *, timeout: float | None = None, name: str = "scheduler") -> dict:
    """The identity a Dask scheduler at ``address`` gives within ``timeout`` [s] (default
    :data:`CONNECT_TIMEOUT_S`): a dict with
    "type" "Scheduler", "n_workers", "total_threads", ... ValueError naming ``name``, the address
    and what was found otherwise (within ``timeout`` + :data:`HTTP_PROBE_S`)."""
    scheme, host, port = parse_address(address, name)
    timeout = CONNECT_TIMEOUT_S if timeout is None else timeout
    context = tls_context(address, name) if scheme == "tls" else None
    deadline = time.monotonic() + timeout
    try:
        sock = _connect(host, port, deadline, timeout)
        try:
            if context is not None:
                sock = _start_tls(sock, context, deadline)
            return _converse(sock, deadline, timeout, tls=context is not None)
        finally:
            sock.close()
    except _Refused as what:
        raise ValueError(f"{name} {address}: {what}") from None


def tls_context(address: str, name: str = "scheduler") -> ssl.SSLContext:
    """The client TLS context of Dask's configuration (``distributed.comm.tls``: ca-file,
    client.cert, client.key), as a Dask client builds it; ValueError saying what to set."""
    from distributed.security import Security

    try:
        context = Security().get_connection_args("client")["ssl_context"]
    except (OSError, ssl.SSLError, ValueError) as e:
        raise ValueError(f"{name} {address}: Dask's TLS configuration cannot be loaded ({e})") from None
    if context is None:
        raise ValueError(f"{name} {address}: a tls:// scheduler needs Dask's TLS configuration, and none is "
                         "set: distributed.comm.tls.ca-file, .client.cert and .client.key (e.g. the environment "
                         "variables DASK_DISTRIBUTED__COMM__TLS__CA_FILE, DASK_DISTRIBUTED__COMM__TLS__CLIENT__CERT "
                         "and DASK_DISTRIBUTED__COMM__TLS__CLIENT__KEY); or give the scheduler's tcp:// address")
    return context


def _left(deadline: float) -> float:
    return max(0.0, deadline - time.monotonic())


def _resolve(host: str, port: int, deadline: float, timeout: float) -> list:
    """getaddrinfo in a daemon thread (it takes no timeout and may ignore Ctrl-C)."""
    out: list = []

    def run():
        try:
            out.append(socket.getaddrinfo(host, port, type=socket.SOCK_STREAM))
        except OSError as e:
            out.append(e)

    thread = threading.Thread(target=run, name="resolve scheduler", daemon=True)
    thread.start()
    thread.join(_left(deadline))
    if not out:
        raise _Refused(f"the name {host!r} was not resolved within {timeout:g} s")
    if isinstance(out[0], OSError):
        raise _Refused(f"the name {host!r} cannot be resolved ({out[0].strerror or out[0]})")
    return out[0]


def _connect(host: str, port: int, deadline: float, timeout: float) -> socket.socket:
    """A connected socket. A refused connection is retried until the deadline, as a Dask client
    does (a scheduler being started)."""
    infos = _resolve(host, port, deadline, timeout)
    delay = 0.05
    while True:
        last = None
        for family, kind, proto, _, addr in infos:
            sock = socket.socket(family, kind, proto)
            try:
                sock.settimeout(max(0.01, _left(deadline)))
                sock.connect(addr)
                return sock
            except TimeoutError:
                sock.close()
                raise _Refused(f"no connection within {timeout:g} s (no answer from {host} port {port})") from None
            except ConnectionRefusedError as e:
                sock.close()
                last = e
            except OSError as e:
                sock.close()
                raise _Refused(f"cannot connect ({e.strerror or e})") from None
            except BaseException:
                sock.close()
                raise
        if _left(deadline) <= 0:
            raise _Refused(f"connection refused for {timeout:g} s (nothing listens at {host} port {port})") from last
        time.sleep(min(delay, _left(deadline)))
        delay = min(2 * delay, 0.5)


def _start_tls(sock: socket.socket, context: ssl.SSLContext, deadline: float) -> socket.socket:
    sock.settimeout(max(0.01, _left(deadline)))
    try:
        return context.wrap_socket(sock, server_hostname=None)
    except TimeoutError:
        raise _Refused("accepted the connection but did not complete a TLS handshake in time") from None
    except ssl.SSLError as e:
        hint = " (a tcp:// scheduler?)" if "WRONG_VERSION" in str(e).upper() else ""
        raise _Refused(f"the TLS handshake failed: {e.reason or e}{hint}") from None
    except OSError as e:
        raise _Refused(f"the TLS handshake failed ({e.strerror or e})") from None


def _converse(sock: socket.socket, deadline: float, timeout: float, tls: bool) -> dict:
    """Handshake, identity, close (steps 2 and 3 of the module docstring)."""
    hello = _read_message(sock, deadline, MAX_HANDSHAKE_BYTES, timeout, first=True, tls=tls)
    if not isinstance(hello, dict) or "pickle-protocol" not in hello:
        raise _Refused(f"not a Dask scheduler: its first message is not a Dask handshake ({_show(hello)})")
    _write_message(sock, {"compression": None, "python": tuple(sys.version_info)[:3],
                          "pickle-protocol": pickle.HIGHEST_PROTOCOL}, deadline)
    _write_message(sock, {"op": "identity", "reply": True}, deadline)
    ident = _read_message(sock, deadline, MAX_REPLY_BYTES, timeout, first=False, tls=tls)
    kind = ident.get("type") if isinstance(ident, dict) else None
    if kind != "Scheduler":
        if kind in ("Worker", "Nanny"):
            of = f" of the scheduler {ident['scheduler']}" if isinstance(ident.get("scheduler"), str) else ""
            raise _Refused(f"not a Dask scheduler: a Dask {kind}{of} answers there; give the scheduler's address")
        raise _Refused(f"not a Dask scheduler: it answered the handshake, but its identity is {_show(ident)}")
    try:
        _write_message(sock, {"op": "close", "reply": False}, deadline)
    except _Refused:
        pass  # it has answered; a lost goodbye does not matter
    return ident


def _show(obj, n: int = 80) -> str:
    text = repr(obj)
    return text if len(text) <= n else text[:n] + "…"


def _recv(sock: socket.socket, n: int, deadline: float) -> bytes:
    """Up to n bytes (fewer only at the deadline or at the peer's end of stream)."""
    buf = bytearray()
    while len(buf) < n:
        left = _left(deadline)
        if left <= 0:
            break
        sock.settimeout(left)
        try:
            data = sock.recv(min(n - len(buf), 1 << 20))
        except TimeoutError:
            break
        except OSError as e:
            raise _Refused(f"the connection failed ({e.strerror or e})") from None
        if not data:
            break
        buf += data
    return bytes(buf)


def _read_message(sock, deadline: float, limit: int, timeout: float, *, first: bool, tls: bool):
    """One Dask message, its lengths checked against ``limit`` [bytes] before they are read."""
    head = _recv(sock, 8, deadline)
    if len(head) < 8:
        raise _Refused(_silence(sock, head, timeout, first, tls))
    (size,) = _Q.unpack(head)
    if head.startswith(b"HTTP/"):
        raise _Refused("not a Dask scheduler: the peer sent HTTP (a web server; a Dask dashboard "
                       "listens on port 8787 by default, the scheduler on 8786)")
    if not 16 <= size <= limit:
        try:
            head += _recv(sock, 24, time.monotonic() + 0.1)  # a little more, to show
        except _Refused:
            pass
        raise _Refused(f"not a Dask scheduler: the peer sent {_show(head, 60)}, not Dask's comm protocol "
                       f"(a message of {size} bytes announced)")
    body = _recv(sock, size, deadline)
    if len(body) < size:
        raise _Refused(f"not a Dask scheduler: a message of {size} bytes announced, {len(body)} received "
                       f"within {timeout:g} s")
    (n,) = _Q.unpack_from(body)
    if not 1 <= n <= MAX_FRAMES or 8 * (1 + n) > size:
        raise _Refused(f"not a Dask scheduler: a message of {n} frames in {size} bytes is not Dask's comm protocol")
    lengths = struct.unpack_from(f"{n}Q", body, 8)
    start = 8 * (1 + n)
    if start + lengths[0] > size:
        raise _Refused("not a Dask scheduler: its message's frames overrun it (not Dask's comm protocol)")
    try:
        import msgpack

        return msgpack.unpackb(body[start:start + lengths[0]], raw=False, strict_map_key=False, use_list=False)
    except Exception as e:  # msgpack's errors: ExtraData, FormatError, StackError, ValueError
        raise _Refused(f"not a Dask scheduler: its message is not msgpack ({type(e).__name__})") from None


def _silence(sock, got: bytes, timeout: float, first: bool, tls: bool) -> str:
    """What to say of a peer that sent fewer than 8 bytes within the deadline (``got``)."""
    if got:
        if got.startswith(b"HTTP"):
            return "not a Dask scheduler: the peer sent HTTP"
        return f"not a Dask scheduler: the peer sent {got!r} and then nothing within {timeout:g} s"
    if not first:
        return f"not a Dask scheduler: it took the handshake but did not answer 'identity' within {timeout:g} s"
    if _ended(sock):
        return "not a Dask scheduler: the peer closed the connection without a word"
    answer = None if tls else _ask_http(sock)
    if answer and answer.startswith(b"HTTP/"):
        return ("not a Dask scheduler: the peer sent HTTP (a web server; a Dask dashboard listens on port 8787 "
                "by default, the scheduler on 8786)")
    if answer and answer[:1] == b"\x15" and answer[1:2] == b"\x03":  # a TLS alert record
        return "not a Dask scheduler over tcp://: the peer speaks TLS (give its tls:// address)"
    said = f"the peer accepted the connection but sent nothing within {timeout:g} s"
    if answer == b"":
        return (f"not a Dask scheduler: {said}, and closed it on an HTTP request (a TLS server? then give its "
                "tls:// address)")
    return f"not a Dask scheduler: {said} (a Dask scheduler sends its handshake at once)"


def _ended(sock) -> bool:
    """Has the peer closed its side (a read returns end of stream at once)?"""
    try:
        sock.settimeout(0.0)
        return sock.recv(1, socket.MSG_PEEK) == b""
    except (BlockingIOError, ssl.SSLWantReadError, TimeoutError):
        return False
    except OSError:
        return True


def _ask_http(sock) -> bytes | None:
    """The first bytes a silent peer answers to an HTTP request within :data:`HTTP_PROBE_S` [s]:
    b"" if it closes or resets the connection, None if it stays silent."""
    try:
        sock.settimeout(HTTP_PROBE_S)
        sock.sendall(b"HEAD / HTTP/1.0\r\n\r\n")
    except OSError:
        return b""
    try:
        answer = _recv(sock, 8, time.monotonic() + HTTP_PROBE_S)
    except _Refused:  # reset
        return b""
    return answer if answer or _ended(sock) else None


def _write_message(sock, msg, deadline: float) -> None:
    import msgpack

    frame = msgpack.packb(msg, use_bin_type=True)
    prelude = struct.pack("QQ", 1, len(frame))
    data = _Q.pack(len(prelude) + len(frame)) + prelude + frame
    sock.settimeout(max(0.01, _left(deadline)))
    try:
        sock.sendall(data)
    except OSError as e:
        raise _Refused(f"the connection failed while sending the handshake ({e.strerror or e})") from None
