"""meshcat's server bound to localhost only: ``python -m mmplan.viewer.local_server``.

meshcat's own ``meshcat.servers.zmqserver`` binds its ZeroMQ socket to 127.0.0.1 but
serves HTTP on every interface; this entry point runs the same bridge with the HTTP
server on 127.0.0.1 too, so a plan is visible only from this machine. Busy ports are
skipped as meshcat does (HTTP from 7000, ZeroMQ from 6000, next free one, each skip
reported on stderr as ``Port: N in use``). It prints ``zmq_url=...`` and
``web_url=...`` on stdout, then serves until terminated.
"""

from __future__ import annotations

import signal
import sys
import warnings

HOST = "127.0.0.1"


def main() -> int:
    with warnings.catch_warnings():  # meshcat 0.3.2 imports a deprecated pyzmq module
        warnings.simplefilter("ignore", DeprecationWarning)
        from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LocalBridge(ZMQWebSocketBridge):
        def make_app(self):
            app = super().make_app()
            listen = app.listen

            def listen_locally(port, **kwargs):
                return listen(port, address=HOST, **kwargs)

            app.listen = listen_locally
            return app

    bridge = LocalBridge(host=HOST)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    signal.signal(
        signal.SIGTERM, lambda *_: bridge.ioloop.add_callback_from_signal(bridge.ioloop.stop)
    )
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
