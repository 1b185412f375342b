"""`make lab` starts JupyterLab wherever `make book` runs (as root too): a headless server on a free port
lists the notebooks through its REST API and runs one cell in a kernel."""

import asyncio
import json
import os
import secrets
import signal
import socket
import subprocess
import time
import urllib.request
import uuid
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _get(url: str, data: bytes | None = None):
    req = urllib.request.Request(url, data=data, method="POST" if data is not None else "GET")
    with urllib.request.urlopen(req, timeout=10) as r:
        return json.loads(r.read())


async def _run_cell(ws_url: str, code: str) -> str:
    from tornado.websocket import websocket_connect

    conn = await websocket_connect(ws_url)
    msg_id = uuid.uuid4().hex
    conn.write_message(json.dumps({
        "header": {"msg_id": msg_id, "username": "test", "session": uuid.uuid4().hex, "msg_type": "execute_request",
                   "version": "5.3"},
        "parent_header": {}, "metadata": {}, "channel": "shell",
        "content": {"code": code, "silent": False, "store_history": False, "user_expressions": {},
                    "allow_stdin": False, "stop_on_error": True}}))
    out = []
    while True:
        raw = await asyncio.wait_for(conn.read_message(), timeout=60)
        assert raw is not None, "the kernel's websocket closed"
        msg = json.loads(raw)
        if msg.get("parent_header", {}).get("msg_id") != msg_id:
            continue
        if msg["msg_type"] == "stream":
            out.append(msg["content"]["text"])
        if msg["msg_type"] == "error":
            raise AssertionError(msg["content"]["evalue"])
        if msg["msg_type"] == "status" and msg["content"]["execution_state"] == "idle":
            conn.close()
            return "".join(out)


@pytest.mark.slow
def test_make_lab_starts_lists_the_notebooks_and_runs_a_cell():
    port, token = _free_port(), secrets.token_hex(16)
    args = f"--no-browser --port={port} --ServerApp.ip=127.0.0.1 --IdentityProvider.token={token}"
    proc = subprocess.Popen(["make", "--no-print-directory", "lab", f"LAB_ARGS={args}"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
                            env={**os.environ, "JUPYTER_CONFIG_DIR": str(ROOT / ".pytest_cache" / "jupyter")})
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.time() + 90
        while True:
            try:
                status = _get(f"{base}/api/status?token={token}")
                break
            except OSError:  # not listening yet (an HTTP error is one too: still starting)
                if proc.poll() is not None or time.time() > deadline:
                    log = proc.stdout.read() if proc.poll() is not None else ""
                    pytest.fail(f"`make lab` did not serve on port {port}:\n{log[-3000:]}")
                time.sleep(0.5)
        assert "started" in status
        listing = _get(f"{base}/api/contents?token={token}")  # the server's root is notebooks/
        names = {item["name"] for item in listing["content"]}
        assert {p.name for p in (ROOT / "notebooks").glob("*.ipynb")} <= names
        kernel = _get(f"{base}/api/kernels?token={token}", data=json.dumps({"name": "python3"}).encode())
        ws = f"ws://127.0.0.1:{port}/api/kernels/{kernel['id']}/channels?token={token}"
        text = asyncio.run(_run_cell(ws, "import os, medaextra.legs as L; print(' '.join(L.LEGS), os.environ.get('MEDAEXTRA_LIVE'))"))
        assert text.strip() == "RF RM RH LF LM LH 1"  # the explorer's controls show in this lab
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            out, _ = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
    if os.geteuid() == 0:
        assert "running as root" in out and "--allow-root" in out
