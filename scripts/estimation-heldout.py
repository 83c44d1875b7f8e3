#!/usr/bin/python3
"""Render a held-out estimation set with `mtp render` and score `mtp estimate` on it.

  scripts/estimation-heldout.py MTP OUT_DIR [--seed N] [--n N]

Wider than ../shared/data/estimation on purpose (issue #3's judging set): any rotation, inverse
magnification up to ±10 % off the setup's nominal, heavier blur (applied before the pixel integration) and noise, exposure from dim to
saturating, distractors on every 4th cross-hairs and checker frame (bright spots and, on half of
them, a faint scratch, away from the intersection; drawn with ImageMagick when `convert` is present), a one-pose resolution group, a rotation sweep and bad inputs
(intersection outside the image, lines far wider than the setup allows). Writes OUT_DIR/{crosshair,
checker,resolution,rotation,bad}/ in the data set's layout, runs `MTP estimate` per group and prints
../shared/tools/score_estimates.py's summary. A measurement tool, not a CI test.
"""
import json
import math
import os
import random
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.path.normpath(os.path.join(HERE, "..", "..", "shared"))
NOMINAL_INV_M = 7.6641


def render(mtp, setup, pose, out_png):
    pose_file = out_png[:-4] + ".pose.json"
    with open(pose_file, "w") as f:
        json.dump(pose, f)
    subprocess.run([mtp, "render", "--setup", setup, "--pose", pose_file, "--out", out_png], check=True,
                   stdout=subprocess.DEVNULL)
    os.remove(pose_file)


def random_pose(rng, pattern):
    return {
        "pattern": pattern,
        "stripe_index": rng.randint(120, 480),
        "row_index": rng.randint(50, 150),
        "theta_rad": rng.uniform(-math.pi, math.pi),
        "offset_u_px": rng.uniform(-150, 150),
        "offset_v_px": rng.uniform(-100, 100),
        "inv_magnification": NOMINAL_INV_M * rng.uniform(0.9, 1.1),
        "psf_sigma_px": rng.uniform(0.5, 1.8),
        "gain_dn": rng.choice([rng.uniform(120, 250), rng.uniform(250, 600), rng.uniform(600, 1400)]),
        "read_noise_dn": rng.uniform(1.0, 8.0),
        "seed": rng.randint(1, 2**31 - 1),
        "prnu_seed": rng.randint(1, 1000),
        "mura_seed": rng.randint(1, 1000),
        # The blur acts before the pixel integration, as in the optics (and the reference
        # renderer); blur_grid 1 would blur the pixel-integrated image, whose sub-pixel locking
        # (0.04 px on a narrow line) is the renderer's, not the estimator's.
        "blur_grid": 4,
    }


def add_distractors(rng, png, truth):
    """Bright spots and a scratch at least 60 px from the intersection (the target stays valid)."""
    if not shutil.which("convert"):
        return
    x0, y0 = truth["x_px"], truth["y_px"]
    draws = []
    for _ in range(rng.randint(1, 4)):
        while True:
            u, v = rng.uniform(10, 630), rng.uniform(10, 470)
            if math.hypot(u - x0, v - y0) > 60:
                break
        r = rng.uniform(2, 8)
        draws += ["-fill", "gray%d" % rng.randint(40, 100), "-draw", "circle %.1f,%.1f %.1f,%.1f" % (u, v, u + r, v)]
    if rng.random() < 0.5:
        # A scratch: a thin faint segment 40-160 px long whose every point stays 60 px from the intersection.
        while True:
            u, v = rng.uniform(10, 630), rng.uniform(10, 470)
            a, length = rng.uniform(0, math.pi), rng.uniform(40, 160)
            u1, v1 = u + length * math.cos(a), v + length * math.sin(a)
            if all(math.hypot(u + k / 10 * (u1 - u) - x0, v + k / 10 * (v1 - v) - y0) > 60 for k in range(11)):
                break
        draws += ["-stroke", "gray%d" % rng.randint(15, 35), "-strokewidth", "%.1f" % rng.uniform(0.8, 1.6),
                  "-draw", "line %.1f,%.1f %.1f,%.1f" % (u, v, u1, v1)]
    subprocess.run(["convert", png] + draws + ["-colorspace", "Gray", "-depth", "8", png], check=True)


def write_truth_only(png, keep):
    """The renderer writes FRAME.json beside FRAME.png; keep it for scored groups, drop it for bad."""
    j = png[:-4] + ".json"
    if not keep and os.path.exists(j):
        os.remove(j)


def main():
    mtp, out = sys.argv[1], sys.argv[2]
    seed = int(sys.argv[sys.argv.index("--seed") + 1]) if "--seed" in sys.argv else 2026
    n = int(sys.argv[sys.argv.index("--n") + 1]) if "--n" in sys.argv else 100
    rng = random.Random(seed)
    setup = os.path.join(SHARED, "data", "estimation", "crosshair", "setup.json")
    checker_setup = os.path.join(SHARED, "data", "estimation", "checker", "setup.json")  # no dots
    for g in ("crosshair", "checker", "resolution", "rotation", "bad"):
        os.makedirs(os.path.join(out, g), exist_ok=True)

    for i in range(n):
        png = os.path.join(out, "crosshair", "crosshair_%03d.png" % i)
        render(mtp, setup, random_pose(rng, "crosshair"), png)
        if i % 4 == 3:
            add_distractors(rng, png, json.load(open(png[:-4] + ".json")))
    for i in range(max(16, n // 3)):
        png = os.path.join(out, "checker", "checker_%03d.png" % i)
        render(mtp, checker_setup, random_pose(rng, "checker"), png)
        if i % 4 == 3:
            add_distractors(rng, png, json.load(open(png[:-4] + ".json")))
    still = random_pose(rng, "crosshair")
    still.update(psf_sigma_px=0.9, gain_dn=450, read_noise_dn=3.0)
    for i in range(100):
        still["seed"] = 1000 + i
        render(mtp, setup, still, os.path.join(out, "resolution", "res_%03d.png" % i))
    for a in range(-180, 180, 15):
        for k in range(3):
            p = random_pose(rng, "crosshair")
            p.update(theta_rad=math.radians(a), psf_sigma_px=0.9, gain_dn=450, read_noise_dn=3.0)
            render(mtp, setup, p, os.path.join(out, "rotation", "rot%d_%d.png" % (a, k)))
    cases = {}
    p = random_pose(rng, "crosshair")
    p.update(offset_u_px=420.0, offset_v_px=30.0, theta_rad=0.2)
    render(mtp, setup, p, os.path.join(out, "bad", "outside_u.png")); cases["outside_u"] = "intersection outside the image"
    p = random_pose(rng, "crosshair")
    p.update(offset_u_px=-40.0, offset_v_px=-300.0, theta_rad=-0.4)
    render(mtp, setup, p, os.path.join(out, "bad", "outside_v.png")); cases["outside_v"] = "intersection outside the image"
    for k, inv_m in enumerate((1.6, 2.2)):
        p = random_pose(rng, "crosshair")
        p.update(inv_magnification=inv_m, offset_u_px=10.0, offset_v_px=5.0)
        name = "wide_%d" % k
        render(mtp, setup, p, os.path.join(out, "bad", name + ".png")); cases[name] = "lines far wider than the setup allows"
    for name in list(cases):
        write_truth_only(os.path.join(out, "bad", name + ".png"), False)
    json.dump(cases, open(os.path.join(out, "bad", "cases.json"), "w"), indent=1)

    est = os.path.join(out, "estimates.jsonl")
    with open(est, "w") as f:
        for g, method, s in (("crosshair", "crosshair", setup), ("checker", "checker", checker_setup),
                             ("resolution", "crosshair", setup), ("rotation", "crosshair", setup),
                             ("bad", "crosshair", setup)):
            files = sorted(os.path.join(out, g, x) for x in os.listdir(os.path.join(out, g)) if x.endswith(".png"))
            subprocess.run([mtp, "estimate", "--method", method, "--setup", s] + files, check=True, stdout=f)
    subprocess.run(["/usr/bin/python3", os.path.join(SHARED, "tools", "score_estimates.py"), out, est], check=True)


if __name__ == "__main__":
    main()
