"""`executive watch`: print feedback and state as they arrive (Ctrl-C to stop)."""

from __future__ import annotations

import json

from executive.commands.clients import add_client_options, connect, next_message, print_feedback


def register(sub) -> None:
    p = sub.add_parser("watch", help="print a running daemon's feedback and state as they arrive")
    p.add_argument("--json", action="store_true", help="one JSON object per message, tagged with its key")
    p.add_argument("--no-state", action="store_true", help="feedback only")
    p.add_argument("--count", type=int, default=0, help="exit after this many feedback messages (0: never)")
    add_client_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    client = connect(args)
    seen = 0
    try:
        fb, st = client.feedback(), client.states()
        import sys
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
