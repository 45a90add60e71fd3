#!/usr/bin/env python3
"""The peer a user would write: the tolerance Monte Carlo of a balanced serial linkage in numpy,
vectorised over samples x poses, the joint torques by central differences of the energy.

Usage (Example 2, case 1; the figures the README quotes):
    poise solve --example paper1-ex2-case1 --json > /tmp/case1.json
    python3 tests/peers/tolerance_numpy.py assets/paper1-ex2-case1.poise.json /tmp/case1.json

It draws k1 +-10 % and ax1 +-0.5 mm uniformly (2000 samples), evaluates every sample at every
pose of a 25 x 25 full-turn grid of the two joints, and prints per joint the P50 and P95 over the
samples of each sample's largest |joint torque|, and the time of the computation alone (in
process: no interpreter start, no file reading).
"""
import json
import sys
import time

import numpy as np


def main():
    project = json.load(open(sys.argv[1]))
    solved = json.load(open(sys.argv[2]))
    values = dict(solved["parameters"])
    links = project["linkage"]["links"]
    springs = [(s["from"], s["to"]) for s in project["linkage"]["springs"]]
    samples, steps = 2000, 25
    g = values.get("g", 9.81)

    t0 = time.perf_counter()
    rng = np.random.default_rng(1)
    k1 = values["k1"] * (1 + 0.10 * rng.uniform(-1, 1, samples))
    ax1 = values["ax1"] + 0.0005 * rng.uniform(-1, 1, samples)
    grid = np.linspace(-np.pi, np.pi, steps)
    phi = np.stack(np.meshgrid(grid, grid, indexing="ij"), -1).reshape(-1, links - 1)  # relative angles

    def energy(phi):
        # phi: (poses, joints) -> U: (samples, poses). Each spring's |B - A|^2 is expanded as
        # |B|^2 - 2 A.B + |A|^2 so that only (samples x poses) arrays are formed.
        theta = np.cumsum(phi, axis=1)  # absolute angles of links 2..n
        c, s = np.cos(theta), np.sin(theta)
        joints = [np.zeros((phi.shape[0], 2))]
        for u in range(2, links + 1):
            joints.append(joints[-1] + values[f"L{u}"] * np.stack([c[:, u - 2], s[:, u - 2]], -1))

        def on(link, x, y):
            # A point of `link` at (x, y) over the poses: (poses, 2); link 1 is the world.
            if link == 1:
                return np.array([x, y])[None, :]
            o, cu, su = joints[link - 2], c[:, link - 2], s[:, link - 2]
            return np.stack([o[:, 0] + x * cu - y * su, o[:, 1] + x * su + y * cu], -1)

        u = np.zeros((samples, phi.shape[0]))
        for j, (a_link, b_link) in enumerate(springs, start=1):
            k = k1[:, None] if j == 1 else values[f"k{j}"]
            b = on(b_link, values[f"bx{j}"], values[f"by{j}"])
            if j == 1 and a_link == 1:
                # The toleranced attachment: A = (ax1 per sample, ay1).
                ay = values["ay1"]
                d2 = (np.sum(b * b, -1)[None, :] - 2 * (np.outer(ax1, b[:, 0]) + ay * b[None, :, 1])
                      + (ax1 * ax1 + ay * ay)[:, None])
            else:
                a = on(a_link, values[f"ax{j}"], values[f"ay{j}"])
                d2 = np.sum((b - a) ** 2, -1)[None, :]
            u = u + 0.5 * k * d2
        for l in range(2, links + 1):
            com = on(l, values[f"sx{l}"], values[f"sy{l}"])
            u = u + values[f"m{l}"] * g * com[None, :, 1]
        return u

    h = 1e-6
    tmax = []
    for i in range(links - 1):
        dp = np.zeros_like(phi)
        dp[:, i] = h
        tau = -(energy(phi + dp) - energy(phi - dp)) / (2 * h)
        tmax.append(np.max(np.abs(tau), axis=1))
    elapsed = time.perf_counter() - t0
    for i, t in enumerate(tmax, start=1):
        print(f"joint {i}: P50 {np.percentile(t, 50):.6g} N·m, P95 {np.percentile(t, 95):.6g} N·m")
    print(f"{samples} samples x {phi.shape[0]} poses: {elapsed * 1e3:.1f} ms (numpy {np.__version__})")


if __name__ == "__main__":
    main()
