"""vfit serve (issue 15): every endpoint and error, 200 requests from 8 concurrent clients, and a
clean stop on SIGTERM. Run by CTest (Web.Api) with VFIT, VFIT_WEB_RULES and VFIT_SOURCE_DIR."""
import json
import os
import signal
import socket
import struct
import subprocess
import threading
import time
import urllib.error
import urllib.request

import pytest

VFIT = os.environ.get("VFIT", "build/apps/vfit")
RULES = os.environ["VFIT_WEB_RULES"]


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


@pytest.fixture(scope="module")
def server():
    port = free_port()
    p = subprocess.Popen([VFIT, "serve", "--rules", RULES, "--port", str(port), "--body-samples", "60"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    for line in p.stdout:
        if line.startswith("serving"):
            break
    else:
        pytest.fail("vfit serve did not start")
    yield f"http://127.0.0.1:{port}", p
    if p.poll() is None:
        p.kill()


def get(url):
    with urllib.request.urlopen(url, timeout=30) as r:
        return r.status, r.read()


def post(url, body):
    data = body if isinstance(body, bytes) else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, method="POST", headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def unpack(buf):
    n = struct.unpack("<I", buf[:4])[0]
    head = json.loads(buf[4:4 + n])
    arrays = {b["name"]: (b["type"], b["offset"], b["count"]) for b in head["buffers"]}
    return head, arrays


SHOPPER = {"garment": "dress", "height": 160, "bust": 84, "waist": 66, "hips": 92}


def test_page_and_three_are_served(server):
    url, _ = server
    status, html = get(url + "/")
    assert status == 200 and b"vfit" in html and b"importmap" in html
    assert get(url + "/app.js")[0] == 200
    assert get(url + "/three/build/three.module.js")[0] == 200


def test_garments_and_topology(server):
    url, _ = server
    g = json.loads(get(url + "/api/garments")[1])
    assert g["garments"]["dress"]["sizes"] == ["S", "M", "L", "XL"]
    head, arrays = unpack(get(url + "/api/topology?garment=dress")[1])
    assert arrays["body.faces"][2] == 3 * 26756
    assert all(s + ".faces" in arrays for s in ["S", "M", "L", "XL"])


def test_fit_returns_every_size_with_its_mesh_map_and_report(server):
    url, _ = server
    status, buf = post(url + "/api/fit", SHOPPER)
    assert status == 200
    head, arrays = unpack(buf)
    assert arrays["body.positions"][2] == 3 * 13380
    rep = head["report"]
    assert [s["size"] for s in rep["sizes"]] == ["S", "M", "L", "XL"]
    assert rep["recommended_size"] in ["S", "M", "L", "XL"] and rep["reason"]
    topo = unpack(get(url + "/api/topology?garment=dress")[1])[1]
    for s in ["S", "M", "L", "XL"]:
        nv = arrays[s + ".positions"][2] // 3
        assert arrays[s + ".values"][2] == nv
        # Offsets are in bounds and 4-byte aligned.
        t, off, count = arrays[s + ".positions"]
        assert off % 4 == 0 and off + 4 * count <= len(buf)
    # One size only: the same garment for that size.
    status, buf1 = post(url + "/api/fit", {**SHOPPER, "sizes": ["M"]})
    head1, arrays1 = unpack(buf1)
    assert [s["size"] for s in head1["report"]["sizes"]] == ["M"]
    a = arrays["M.positions"]
    b = arrays1["M.positions"]
    assert buf[a[1]:a[1] + 4 * a[2]] == buf1[b[1]:b[1] + 4 * b[2]]


@pytest.mark.parametrize("body,status,fragment", [
    (b"not json", 400, "not JSON"),
    (b"[1, 2]", 400, "JSON object"),
    ({"garment": "skirt", "height": 160, "bust": 84, "waist": 66, "hips": 92}, 404, "unknown garment"),
    ({"garment": "dress", "height": 160, "bust": 300, "waist": 66, "hips": 92}, 400, "outside the model's range"),
    ({"garment": "dress", "height": "tall", "bust": 84, "waist": 66, "hips": 92}, 400, "height: a number"),
    ({"garment": "dress", "bust": 84, "waist": 66, "hips": 92}, 400, "height: a number"),
    ({**SHOPPER, "map": "heat"}, 400, "map"),
    ({**SHOPPER, "sizes": ["XXL"]}, 400, "unknown size"),
    ({**SHOPPER, "sizes": "M"}, 400, "sizes"),
])
def test_bad_requests_get_4xx_with_a_json_error_and_the_server_lives(server, body, status, fragment):
    url, p = server
    got, buf = post(url + "/api/fit", body)
    assert got == status
    assert fragment in json.loads(buf)["error"]
    assert p.poll() is None
    assert post(url + "/api/fit", SHOPPER)[0] == 200


def test_oversized_requests_are_refused(server):
    url, p = server
    got, _ = post(url + "/api/fit", b"{" + b" " * 200000 + b"}")
    assert got == 413
    assert get(url + "/api/garments")[0] == 200 and p.poll() is None


def test_200_requests_from_8_clients_are_all_answered(server):
    url, _ = server
    results, lock = [], threading.Lock()

    def client(k):
        for i in range(25):
            body = {**SHOPPER, "bust": 80 + (k * 25 + i) % 20, "sizes": ["M"]}
            t0 = time.perf_counter()
            status, buf = post(url + "/api/fit", body)
            dt = time.perf_counter() - t0
            ok = status == 200 and unpack(buf)[0]["report"]["sizes"][0]["size"] == "M"
            with lock:
                results.append((ok, dt))

    threads = [threading.Thread(target=client, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 200 and all(ok for ok, _ in results)
    lat = sorted(dt for _, dt in results)
    print(f"\n200 requests, 8 clients: p50 {1000 * lat[99]:.0f} ms, p95 {1000 * lat[189]:.0f} ms")


def test_sigterm_stops_the_server_cleanly(server):
    url, p = server
    p.send_signal(signal.SIGTERM)
    assert p.wait(timeout=10) == 0
    assert "stopped" in p.stdout.read()
