"""The teaching page: an HTTP/WebSocket server that is a Zenoh client of the daemon, and the page's
static files (plain HTML, CSS and JavaScript; no build step, nothing fetched at run time).

Layer rule: imports only link, vocabulary and language — never session, hw or decision — so the page
can run on another machine than the robot.
"""
