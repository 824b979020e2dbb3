"""Match outputs: the rerun recording, the match log, video, replays and live viewing."""

import os

# match.rrd is written without a footer (rerun_log.py says why); rerun warns about that on every
# file sink, in Rust, before any Python logging. The level is read when rerun is first imported,
# and every import of rerun here is below this package. A RUST_LOG of the user's own is kept.
os.environ.setdefault("RUST_LOG", "warn,re_log_encoding::rrd::file_sink=error")
