"""Reaching a running Dask scheduler without hanging on a peer that is not one.

:func:`connect_scheduler` is how :func:`medaextra.experiments.selforg.run_seeds` (``scheduler=ADDRESS``)
connects: bounded in time whatever answers at the address, and a clear :class:`ValueError` naming the
option and the address for anything that is not a scheduler.
"""

from __future__ import annotations

from medaextra.validation import check_finite, invalid


def connect_scheduler(address: str, timeout_s: float, owner: str = "run_seeds"):
    """A :class:`distributed.Client` of the Dask scheduler at ``address``, within about ``timeout_s`` s.

    The peer is asked who it is first (Dask's ``identity`` call, under :func:`asyncio.wait_for` in a
    helper thread that is also given a hard deadline), and a client is made only for a scheduler: a
    peer that is not one (an HTTP server, a listener that never answers) can hold Dask's own handshake
    far past its timeout, or send a frame header that makes it try to allocate exabytes.

    Raises
    ------
    ValueError
        ``<owner>.scheduler`` (or ``<owner>.timeout_s``) named with the reason.
    """
    import asyncio
    import threading

    from distributed import Client

    check_finite(owner, "timeout_s", timeout_s)
    if not 0 < timeout_s <= 600:
        raise invalid(owner, "timeout_s", timeout_s, "in (0, 600] s")
    if not isinstance(address, str) or not address.strip():
        raise invalid(owner, "scheduler", address, "None, 'local' or a Dask scheduler address")

    async def identity():
        from distributed.core import rpc

        async with rpc(address, timeout=timeout_s) as peer:
            return await peer.identity()

    box: dict = {}

    def ask():
        try:
            box["identity"] = asyncio.run(asyncio.wait_for(identity(), timeout_s))
        except BaseException as exc:  # noqa: BLE001 - whatever a bad peer causes means "not a scheduler"
            box["error"] = exc

    helper = threading.Thread(target=ask, name="dask-identity", daemon=True)
    helper.start()
    helper.join(timeout_s + 5.0)

    def fail(why: str):
        return invalid(owner, "scheduler", address, f"the address of a running Dask scheduler ({why})")

    exc = box.get("error")
    if helper.is_alive() or isinstance(exc, (asyncio.TimeoutError, TimeoutError)):
        raise fail(f"no answer within {timeout_s:g} s")
    if exc is not None:
        raise fail(f"{type(exc).__name__}: {str(exc)[:160] or 'no detail'}")
    ident = box.get("identity")
    if not isinstance(ident, dict) or ident.get("type") != "Scheduler":
        kind = ident.get("type") if isinstance(ident, dict) else type(ident).__name__
        raise fail(f"the peer there is {kind!r}, not a scheduler")
    try:
        return Client(address, timeout=f"{timeout_s}s", set_as_default=False)
    except Exception as exc:  # noqa: BLE001 - it answered as a scheduler a moment ago
        raise fail(f"{type(exc).__name__}: {str(exc)[:160] or 'no detail'}") from None
