"""`hsm-soccer snapshot --out FILE.png`: the 3v3 world from the broadcast camera beside a head view."""

from __future__ import annotations

import argparse
import os


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("snapshot", help="render the 3v3 world and one robot's head camera to a PNG")
    p.add_argument("--out", required=True, help="PNG file to write")
    p.add_argument("--robot", default="home_2", help="whose head camera to show (default home_2)")
    p.add_argument("--settle", type=float, default=0.5, help="simulated seconds before the picture")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import cv2
    import mujoco
    import numpy as np

    from matches.arena import build_world, default_3v3
    from perception.rendering import make_renderer, render_camera
    from robot_models import HEAD_CAMERA

    if not args.out.lower().endswith(".png"):
        raise ValueError(f"--out must name a .png file, got {args.out!r}")
    world = build_world(default_3v3())
    prefixes = [p.rstrip("/") for p in world.config.robot_prefixes()]
    if args.robot not in prefixes:
        raise ValueError(f"unknown robot {args.robot!r}; this world has {', '.join(prefixes)}")
    model, data = world.model, world.make_data()
    for _ in range(int(args.settle / model.opt.timestep)):
        mujoco.mj_step(model, data)
    wide = render_camera(make_renderer(model, 960, 540), data, "broadcast")
    head = render_camera(make_renderer(model, 320, 240), data, f"{args.robot}/{HEAD_CAMERA}")
    assert isinstance(head, np.ndarray)  # the renderer's RGB image (render_camera is typed object)
    head = cv2.resize(head, (720, 540), interpolation=cv2.INTER_NEAREST)
    cv2.putText(
        head, f"{args.robot} head camera (320x240)", (10, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.8, (255, 255, 255), 2
    )
    image = np.concatenate([wide, head], axis=1)
    folder = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(folder, exist_ok=True)
    tmp = os.path.join(folder, ".tmp-" + os.path.basename(args.out))
    if not cv2.imwrite(tmp, cv2.cvtColor(image, cv2.COLOR_RGB2BGR)):
        raise ValueError(f"could not write {args.out}")
    os.replace(tmp, args.out)
    print(f"snapshot: {args.out} ({image.shape[1]}x{image.shape[0]})")
    return 0
