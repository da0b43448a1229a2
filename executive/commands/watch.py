"""`executive watch`: print feedback and state as they arrive (Ctrl-C to stop).

The daemon's liveliness is watched too: when it goes away (stopped or killed) watch says so at once
and keeps waiting for it to come back.
"""

from __future__ import annotations

import json
import sys

from executive.commands.clients import add_client_options, connect, gone_text, next_message, print_feedback


def register(sub) -> None:
    p = sub.add_parser("watch")
    p.add_argument("--json", action="store_true",
                   help='one JSON object per message, tagged with its key ({"key": "feedback" | "state" |'
                        ' "alive", ...})')
    p.add_argument("--no-state", action="store_true", help="feedback only")
    p.add_argument("--count", type=int, default=0, metavar="N",
                   help="exit after this many feedback messages (0: never)")
    add_client_options(p)  # --instructor too: one set of options works for every client
    p.set_defaults(func=run)


def run(args) -> int:
    client = connect(args)
    seen = 0

    def presence(alive: bool) -> None:
        if args.json:
            print(json.dumps({"key": "alive", "alive": alive}), flush=True)
        print(f"[the daemon for robot '{args.robot}' is back]" if alive else
              f"[{gone_text(client)}; waiting for it to come back]", file=sys.stderr, flush=True)
    try:
        client.on_presence(presence)
        fb, st = client.feedback(), client.states()
        print(f"watching l3d/{args.robot} feedback and state (Ctrl-C to stop)", file=sys.stderr, flush=True)
        while args.count == 0 or seen < args.count:
            msg = next_message(fb, 0.05)
            if msg is not None:
                seen += 1
                if args.json:
                    print(json.dumps({"key": "feedback", **msg}), flush=True)
                else:
                    print_feedback(msg)
            if not args.no_state:
                for s in st.drain():
                    if args.json:
                        print(json.dumps({"key": "state", **s}), flush=True)
                    else:
                        print(f"      state {s['mode']:<10} running={s['running']}  "
                              + ", ".join(f"{k}={v}" for k, v in s["state"].items()), flush=True)
    except KeyboardInterrupt:
        pass
    finally:
        client.close()
    return 0
