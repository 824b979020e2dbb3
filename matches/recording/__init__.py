"""Match outputs: H.264 video, rerun recording, result.json."""
