"""The editor's own small web server: the page, its assets and one websocket, on loopback.

Only the editor's page can use it (as Jupyter does it):

- it binds 127.0.0.1 unless told otherwise;
- every request's ``Host`` must name the address served (``127.0.0.1:PORT`` or
  ``localhost:PORT``): a DNS-rebinding page gets 403;
- the page and the socket need the per-run secret ``token`` of the URL the command
  prints (:func:`secrets.token_urlsafe`, compared in constant time);
- the socket's ``Origin`` must be the served address: a page from another origin is
  refused before it is sent anything;
- a message is at most :data:`~.protocol.MAX_MESSAGE` bytes; what it says is checked
  by the editor (:mod:`.protocol`).

The server runs an asyncio loop in a thread of its own; :meth:`PageServer.send` may be
called from any thread. Each page has an outbox: a message with a ``slot`` (the control
points, the state) replaces one of the same slot not yet sent, so a slow page is never
sent stale meshes.
"""

from __future__ import annotations

import asyncio
import hmac
import logging
import mimetypes
import secrets
import threading
from collections import OrderedDict
from http import HTTPStatus
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

from websockets.asyncio.server import serve
from websockets.datastructures import Headers
from websockets.http11 import Response

from .protocol import MAX_MESSAGE

__all__ = ["PageServer", "Outbox", "STATIC"]

STATIC = Path(__file__).with_name("static")
log = logging.getLogger("facerender.editor")


class Outbox:
    """Messages waiting for one page, in order; a slotted message replaces its slot's."""

    def __init__(self):
        self.items: OrderedDict = OrderedDict()
        self.event = asyncio.Event()
        self._n = 0

    def put(self, data, slot: str | None = None) -> None:
        if slot is None:
            self._n += 1
            slot = ("#", self._n)
        self.items.pop(slot, None)
        self.items[slot] = data
        self.event.set()

    def take(self):
        return self.items.popitem(last=False)[1] if self.items else None


class PageServer:
    """Serve ``routes`` (path -> file) and one websocket at ``/ws``.

    Parameters
    ----------
    on_message : callable(client_id, text)
        Called in the server's thread for every message a page sends.
    on_connect, on_disconnect : callable(client_id)
    files : dict {url path: Path}
        What may be fetched (the page, its script, three.js); nothing else is served.
    host, port : str, int
        ``port=0`` picks a free one (see :attr:`port`).
    """

    def __init__(self, on_message, on_connect, on_disconnect, files: dict, host: str = "127.0.0.1", port: int = 0):
        self.on_message, self.on_connect, self.on_disconnect = on_message, on_connect, on_disconnect
        self.files = dict(files)
        self.host = host
        self.token = secrets.token_urlsafe(24)
        self.clients: dict[int, tuple] = {}  # id -> (connection, outbox)
        self.refused: list[str] = []  # why requests were refused (tests read it)
        self._ids = 0
        self._loop = asyncio.new_event_loop()
        self._stopped = threading.Event()
        started = threading.Event()
        failure: list = []
        self._thread = threading.Thread(target=self._run, args=(port, started, failure), daemon=True,
                                        name="facerender-edit-server")
        self._thread.start()
        started.wait(30)
        if failure:
            raise failure[0]
        # Names the page may be reached by: the address served, and localhost for loopback.
        names = {f"{host}:{self.port}"}
        if host in ("127.0.0.1", "localhost", "::1"):
            names |= {f"127.0.0.1:{self.port}", f"localhost:{self.port}"}
        self.hosts = names
        self.origins = {f"http://{n}" for n in names}

    # -- the address ---------------------------------------------------------------
    @property
    def url(self) -> str:
        """The page's URL with the token: what the command prints."""
        return f"http://{self.host}:{self.port}/?token={self.token}"

    # -- thread and loop -----------------------------------------------------------
    def _run(self, port, started, failure):
        asyncio.set_event_loop(self._loop)

        async def main():
            try:
                self._server = await serve(self._session, self.host, port, process_request=self._check,
                                           max_size=MAX_MESSAGE, compression=None, ping_interval=None,
                                           logger=logging.getLogger("facerender.editor.websockets"))
            except OSError as exc:
                failure.append(exc)
                started.set()
                return
            self.port = self._server.sockets[0].getsockname()[1]
            started.set()
            await self._server.serve_forever()

        try:
            self._loop.run_until_complete(main())
        except asyncio.CancelledError:
            pass
        finally:
            self._stopped.set()

    def stop(self, timeout: float = 5.0) -> None:
        """Close every page and stop serving (from any thread; returns within ``timeout``)."""
        if self._stopped.is_set() or not self._thread.is_alive():
            return

        def close():
            for conn, _ in list(self.clients.values()):
                conn.transport.abort()
            self._server.close()

        self._loop.call_soon_threadsafe(close)
        self._thread.join(timeout)

    # -- HTTP: the checks ------------------------------------------------------------
    def _refuse(self, status: HTTPStatus, why: str) -> Response:
        self.refused.append(why)
        body = f"{status.value} {status.phrase}: {why}\n".encode()
        headers = Headers([("Content-Type", "text/plain; charset=utf-8"), ("Content-Length", str(len(body))),
                           ("Cache-Control", "no-store")])
        return Response(status.value, status.phrase, headers, body)

    def _token_ok(self, query: dict) -> bool:
        given = query.get("token", [""])[0]
        return hmac.compare_digest(given.encode(), self.token.encode())

    def _check(self, connection, request):
        url = urlsplit(request.path)
        query = parse_qs(url.query)
        if request.headers.get("Host", "") not in self.hosts:
            return self._refuse(HTTPStatus.FORBIDDEN, f"Host {request.headers.get('Host')!r} is not this editor")
        if url.path == "/ws":
            if request.headers.get("Origin") not in self.origins:
                return self._refuse(HTTPStatus.FORBIDDEN, f"Origin {request.headers.get('Origin')!r} is not the editor's page")
            if not self._token_ok(query):
                return self._refuse(HTTPStatus.FORBIDDEN, "the socket needs the token of the URL the command printed")
            return None  # on to the websocket handshake
        if url.path == "/":
            if not self._token_ok(query):
                return self._refuse(HTTPStatus.FORBIDDEN, "open the URL that `facerender edit` printed (it has the token)")
            return self._file(self.files["/"])
        path = self.files.get(url.path)
        if path is None:
            return self._refuse(HTTPStatus.NOT_FOUND, f"no {url.path}")
        return self._file(path)

    @staticmethod
    def _file(path: Path) -> Response:
        body = path.read_bytes()
        kind = "text/javascript" if path.suffix in (".js", ".mjs") else (mimetypes.guess_type(path.name)[0] or "text/plain")
        headers = Headers([("Content-Type", f"{kind}; charset=utf-8"), ("Content-Length", str(len(body))),
                           ("Cache-Control", "no-store"), ("X-Content-Type-Options", "nosniff"),
                           ("Content-Security-Policy", "default-src 'self'; connect-src 'self'; "
                                                       "style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:"),
                           ("Referrer-Policy", "no-referrer")])
        return Response(200, "OK", headers, body)

    # -- websocket -----------------------------------------------------------------
    async def _session(self, connection):
        self._ids += 1
        cid = self._ids
        box = Outbox()
        self.clients[cid] = (connection, box)

        async def writer():
            while True:
                await box.event.wait()
                box.event.clear()
                while (data := box.take()) is not None:
                    await connection.send(data)

        task = asyncio.ensure_future(writer())
        try:
            self.on_connect(cid)
            async for text in connection:
                self.on_message(cid, text)
        except Exception:  # a connection lost mid-message is no reason to stop serving
            log.debug("page %s went away", cid, exc_info=True)
        finally:
            task.cancel()
            self.clients.pop(cid, None)
            self.on_disconnect(cid)

    def send(self, data, client: int | None = None, slot: str | None = None) -> None:
        """Queue ``data`` (str or bytes) for one page or every page; any thread."""

        def put():
            targets = [client] if client is not None else list(self.clients)
            for cid in targets:
                entry = self.clients.get(cid)
                if entry is not None:
                    entry[1].put(data, slot)

        if threading.current_thread() is self._thread:
            put()
        else:
            self._loop.call_soon_threadsafe(put)
