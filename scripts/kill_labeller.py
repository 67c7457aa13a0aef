#!/usr/bin/python3
"""A scripted person at `seer label serve`, for scripts/kill_campaign.sh.

    kill_labeller.py LOGIN_URL ACKED_FILE [--seconds S]

Logs in with the URL the server printed, then labels the open session's pairs as fast as the
server hands them out (left for even pair ids, right for odd, equal for multiples of 5) and
appends "pair_id choice" to ACKED_FILE for every label the server acknowledged with a 2xx, before
asking for the next pair. It exits when the server goes away (the campaign killed it), after S
seconds, or when no pair is left. Standard library only (Debian's /usr/bin/python3).
"""
import argparse
import http.client
import json
import sys
import time
import urllib.parse


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("login_url")
    ap.add_argument("acked")
    ap.add_argument("--seconds", type=float, default=600)
    a = ap.parse_args()
    u = urllib.parse.urlsplit(a.login_url)
    host = f"{u.hostname}:{u.port}"
    end = time.monotonic() + a.seconds
    try:
        c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
        c.request("GET", f"{u.path}?{u.query}", headers={"Host": host})
        r = c.getresponse()
        r.read()
        cookie = r.getheader("Set-Cookie", "").split(";")[0]
        if r.status != 303 or not cookie:
            sys.exit(f"login failed: HTTP {r.status}")
        out = open(a.acked, "a")
        while time.monotonic() < end:
            # One request per connection, as the server serves them.
            c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
            c.request("GET", "/api/next", headers={"Host": host, "Cookie": cookie})
            r = c.getresponse()
            body = r.read()
            if r.status == 429:
                time.sleep(0.05)
                continue
            pairs = json.loads(body)["pairs"]
            if not pairs:
                return 0
            pid = pairs[0]["pair_id"]
            choice = "equal" if pid % 5 == 0 else "left" if pid % 2 == 0 else "right"
            data = json.dumps({"pair_id": pid, "choice": choice})
            c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
            c.request("POST", "/api/label", body=data,
                      headers={"Host": host, "Cookie": cookie, "Origin": f"http://{host}",
                               "Content-Type": "application/json"})
            r = c.getresponse()
            r.read()
            if 200 <= r.status < 300:
                out.write(f"{pid} {choice}\n")
                out.flush()
            elif r.status == 429:
                time.sleep(0.05)
    except (ConnectionError, OSError, http.client.HTTPException):
        return 0  # the server was killed
    return 0


if __name__ == "__main__":
    sys.exit(main())
