"""Who may use the inspector's page: every request's ``Host``, ``Origin`` and (remote) token.

Any web page open in the user's browser can send requests to ``127.0.0.1``; the checks here make
the inspector answer only its own page. Every request must name, in ``Host``, an address the
inspector serves (``127.0.0.1:<port>``, ``localhost:<port>``, ``[::1]:<port>`` when bound there,
and with ``allow_remote`` the bound host, this machine's names and ``host_names``): that stops
DNS rebinding. The WebSocket handshake and every request other than GET/HEAD must carry an
``Origin`` equal to the page's own (``http://`` + that ``Host``); ``null`` and a missing Origin
are refused (our own tools and tests send the right one). A GET that carries a foreign Origin
is refused as well. With a token (``allow_remote:=true``), every request must also present it:
the printed URL's ``?token=`` is exchanged on ``/`` for an HttpOnly, SameSite=Strict cookie
(then the page's URL no longer shows it), or a client sends ``Authorization: token <token>``;
comparisons use :func:`hmac.compare_digest`. A refusal is a 403 with a one-line reason, logged
the first time that reason and value are seen (a page that retries every second logs once).
"""
from __future__ import annotations

import hmac
import secrets
import socket
import sys
from collections import Counter
from collections.abc import Callable, Iterable
from typing import Any, NamedTuple
from urllib.parse import urlsplit

from aiohttp import hdrs, web

LOOPBACK_NAMES = ("127.0.0.1", "localhost")
WILDCARDS = ("0.0.0.0", "::", "")
MAX_LOGGED = 50
"""Distinct refusals logged in full; later ones are only counted."""
SAFE_METHODS = ("GET", "HEAD")


class Refusal(NamedTuple):
    """Why a request is refused: ``kind`` (host, origin, token, starting), the one-line
    ``reason`` sent back, and the offending ``value`` (what the log is deduplicated on)."""

    kind: str
    reason: str
    value: str


def new_token() -> str:
    """A fresh token for ``allow_remote`` (256 bits, URL-safe)."""
    return secrets.token_urlsafe(32)


def _bracketed(name: str) -> str:
    name = name.strip().lower()
    return f"[{name}]" if ":" in name and not name.startswith("[") else name


def split_host(value: str) -> tuple[str, int] | None:
    """``Host`` (or an origin's authority) as (lower-case name, port); None when malformed.
    IPv6 names keep their brackets; a missing port is 80."""
    value = value.strip().lower()
    if value.startswith("["):
        name, sep, rest = value.partition("]")
        name += sep
        if not sep or (rest and not rest.startswith(":")):
            return None
        port_text = rest[1:]
    else:
        name, sep, port_text = value.partition(":")
        if ":" in port_text:
            return None
    if not name or name == "[]":
        return None
    if not sep or not port_text:
        return name, 80
    if not port_text.isdigit() or not 0 < int(port_text) < 65536:
        return None
    return name, int(port_text)


class AccessPolicy:
    """The admission checks of one inspector app (see the module docstring).

    Until :meth:`configure` has given the port every request is refused. ``refused`` counts
    refusals by reason, for tests and for the log.
    """

    def __init__(self) -> None:
        self.names: frozenset[str] = frozenset()
        self.port: int | None = None
        self.token: str | None = None
        self.host = "127.0.0.1"
        self.refused: Counter[str] = Counter()
        self._logged: set[tuple[str, str]] = set()  # (reason, value) already logged
        self._log: Callable[[str], None] = _stderr

    @property
    def cookie(self) -> str:
        """The token cookie's name; per port, as cookies do not tell ports apart."""
        return f"taig_inspector_{self.port}"

    def configure(self, host: str, port: int, *, allow_remote: bool = False,
                  host_names: Iterable[str] = (), token: str | None = None,
                  log: Callable[[str], None] | None = None) -> None:
        """Serve ``host``:``port``; with ``allow_remote`` also the machine's and ``host_names``'
        names. ``token`` (required with ``allow_remote``) is then asked of every request."""
        if allow_remote and not token:
            raise ValueError("allow_remote needs a token")
        host = host.strip().lower()
        names = set(LOOPBACK_NAMES)
        if host in ("::1", "::", "localhost"):
            names.add("[::1]")
        if allow_remote:
            if host not in WILDCARDS:
                names.add(_bracketed(host))
            names.update(_bracketed(n) for n in _machine_names())
            names.update(_bracketed(n) for n in host_names if n.strip())
        elif host not in LOOPBACK_NAMES + ("::1",):
            raise ValueError(f"host {host!r} is not a loopback address (allow_remote is off)")
        self.host, self.port, self.token = host, int(port), token
        self.names = frozenset(names)
        if log is not None:
            self._log = log

    def url(self) -> str:
        """The page's URL to print: with ``?token=`` when a token is asked."""
        if self.host in WILDCARDS:
            shown = socket.gethostname().lower() or "127.0.0.1"
        else:
            shown = _bracketed(self.host)
        base = f"http://{shown}:{self.port}/"
        return f"{base}?token={self.token}" if self.token else base

    # --- the checks ----------------------------------------------------------------------------
    def check(self, request: web.BaseRequest, token: bool = True) -> Refusal | None:
        """None when ``request`` is admitted, else why not (``token``: check it too)."""
        if self.port is None:
            return Refusal("starting", "the inspector is not serving yet", "")
        hosts = request.headers.getall(hdrs.HOST, [])
        if len(hosts) != 1:
            return Refusal("host", "the request must carry one Host header", str(len(hosts)))
        host = split_host(hosts[0])
        if host is None or host[0] not in self.names or host[1] != self.port:
            return Refusal("host", f"Host {hosts[0]!r} is not an address this inspector serves "
                           f"({self._served()}; with allow_remote, add names with "
                           "host_names:=...)", hosts[0])
        origins = request.headers.getall(hdrs.ORIGIN, [])
        websocket = request.headers.get(hdrs.UPGRADE, "").lower() == "websocket"
        if len(origins) > 1:
            return Refusal("origin", "the request carries more than one Origin header", "")
        if origins:
            reason = self._foreign_origin(origins[0], host)
            if reason:
                return Refusal("origin", reason, origins[0])
        elif websocket or request.method not in SAFE_METHODS:
            what = "the WebSocket" if websocket else f"a {request.method} request"
            return Refusal("origin", f"{what} needs an Origin header naming this page "
                           f"(http://{hosts[0]})", "missing")
        if token and self.token is not None and not self._has_token(request):
            return Refusal("token", "this inspector needs its token: open the URL it printed "
                           f"at start (http://{hosts[0]}/?token=...)", "")
        return None

    def _foreign_origin(self, origin: str, host: tuple[str, int]) -> str | None:
        own = f"http://{host[0]}" + ("" if host[1] == 80 else f":{host[1]}")
        if origin == "null":
            return f"Origin 'null' is not this page's origin ({own})"
        try:
            url = urlsplit(origin)
        except ValueError:
            url = None
        if (url is None or url.scheme != "http" or url.path or url.query or url.fragment
                or "@" in url.netloc or split_host(url.netloc) != host):
            return f"Origin {origin!r} is not this page's origin ({own})"
        return None

    def _has_token(self, request: web.BaseRequest) -> bool:
        given = request.cookies.get(self.cookie)
        if given is None:
            scheme, _, value = request.headers.get(hdrs.AUTHORIZATION, "").partition(" ")
            given = value.strip() if scheme.lower() == "token" else None
        return given is not None and self.token_matches(given)

    def token_matches(self, given: str) -> bool:
        """Whether ``given`` is the token (constant time)."""
        if self.token is None:
            return False
        return hmac.compare_digest(given.encode("utf-8", "replace"), self.token.encode("utf-8"))

    def _served(self) -> str:
        return ", ".join(f"{name}:{self.port}" for name in sorted(self.names))

    # --- the middleware ------------------------------------------------------------------------
    @web.middleware
    async def middleware(self, request: web.Request, handler: Callable[[web.Request], Any]
                         ) -> web.StreamResponse:
        """aiohttp middleware: refuse, exchange a URL token for the cookie, or pass on."""
        exchanged = self._url_token(request)
        if exchanged is not None:
            return exchanged
        refusal = self.check(request)
        if refusal is not None:
            return self.refuse(request, refusal)
        return await handler(request)

    def _url_token(self, request: web.Request) -> web.StreamResponse | None:
        """``GET /?token=...`` (Host and Origin admitted): set the cookie and go to ``/``."""
        if (self.token is None or request.method not in SAFE_METHODS or request.path != "/"
                or "token" not in request.query):
            return None
        if request.headers.get(hdrs.UPGRADE, "").lower() == "websocket":
            return None
        return self._exchange(request)

    def _exchange(self, request: web.Request) -> web.StreamResponse:
        refusal = self.check(request, token=False)
        if refusal is not None:
            return self.refuse(request, refusal)
        if not self.token_matches(request.query.get("token", "")):
            return self.refuse(request, Refusal(
                "token", "wrong token: open the URL the inspector printed at start", "wrong"))
        response = web.Response(status=303, headers={hdrs.LOCATION: "/"})
        response.set_cookie(self.cookie, self.token, httponly=True, samesite="Strict", path="/")
        return response

    def refuse(self, request: web.BaseRequest, refusal: Refusal) -> web.Response:
        """A 403 with the reason; logged the first time that reason and value are seen."""
        self.refused[refusal.kind] += 1
        key = (refusal.reason, refusal.value)
        if key not in self._logged and len(self._logged) < MAX_LOGGED:
            self._logged.add(key)
            peer = request.remote or "?"
            self._log(f"inspector: refused {request.method} {request.path} from {peer}: "
                      f"{refusal.reason}" + (" (further refusals are counted, not logged)"
                                             if len(self._logged) == MAX_LOGGED else ""))
        return web.Response(status=403, text=f"403 refused: {refusal.reason}\n",
                            headers={"X-Content-Type-Options": "nosniff",
                                     "Cache-Control": "no-store"})


def _machine_names() -> set[str]:
    """This machine's host names and the addresses they resolve to (best effort)."""
    found = {socket.gethostname(), socket.getfqdn()}
    for name in list(found):
        try:
            for info in socket.getaddrinfo(name, None):
                found.add(str(info[4][0]))
        except OSError:
            pass
    return {n for n in found if n}


def _stderr(text: str) -> None:
    print(text, file=sys.stderr, flush=True)
