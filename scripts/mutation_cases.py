#!/usr/bin/env python3
"""Mutated data files for `scripts/mutation_run.sh`: makes each case from a clean data root, runs the rvinav
command that reads the mutated file and classifies the outcome (issue 23). Deterministic from --seed.

Outcomes: `accepted` (exit 0), `rejected` (exit 2, exactly one `error:` line on stderr and it names the
mutated file), `finding` (anything else: a signal, another exit status, several error lines, a line that
does not name the file, a timeout, a `.tmp.` file left behind, output written by a failed command, or a
file written outside the places the command writes to).
"""
import argparse
import copy
import gzip
import json
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import time

SCENE = "synth_000002"  # the val_unseen house of the tiny data root
SCENE_DIR = f"d/scene_datasets/synth/{SCENE}"
VLN_GZ = "d/datasets/r2r_synth/val_unseen/val_unseen.json.gz"
GT_GZ = "d/datasets/r2r_synth/val_unseen/val_unseen_gt.json.gz"
VLN_JSON = "d/datasets/r2r_plain/val_unseen.json"
OBJNAV_GZ = "d/datasets/objectnav_synth/val_unseen/val_unseen.json.gz"

EVAL_VLN = ["eval", "--agent", "forward", "--action-space", "low_level", "--data", "d", "--split", "val_unseen",
            "--run", "m"]
EVAL_PLAIN = EVAL_VLN + ["--dataset", VLN_JSON]
EVAL_GRAPH = ["eval", "--agent", "oracle-graph", "--data", "d", "--split", "val_unseen", "--run", "m"]
EVAL_OBJNAV = ["eval", "--task", "objectnav", "--agent", "forward", "--action-space", "low_level", "--data", "d",
               "--split", "val_unseen", "--run", "m"]
SHOW_EP = ["show", "--episodes", VLN_GZ, "--id", "1", "--out", "d/show/ep.png", "--data", "d"]
SHOW_OUTCOMES = ["show", "outcomes", "--results", "d/results/m", "--data", "d", "--out", "d/show/outcomes"]
SWAP = ["episodes", "swap-instructions", "--dataset", "d/datasets/r2r_synth", "--split", "val_unseen",
        "--out", "d/swap"]
SHOW_PLAN = ["show", "--plan", f"{SCENE_DIR}/{SCENE}.glb", "--out", "d/show/plan.png"]

# Where a command may write: its outputs, and the derived files of rvinav's own houses (a changed scene gets
# its navmesh and graph rebuilt beside it).
OUTPUTS = ("d/results/m/", "d/show/", "d/swap/")
DERIVED = re.compile(r"^d/(scene_datasets/.*\.(navmesh|navgraph\.json)|cache/.*)$")

HOSTILE_IDS = ["../../../../outside/pwn", "a/b", "/etc/passwd", "..", ".", "", "x" * 70000, "nul\u0000byte",
               "synth/../../../../outside/x.glb", "data/scene_datasets/../../outside.glb", "/tmp/outside.glb",
               "%s%n%x", "C:\\windows\\x.glb", "~/x.glb", "synth/synth_000002/synth_000002.glb/..",
               "synth//synth_000002//synth_000002.glb", "-1", "1e999", "\u202e\u0645"]
HOSTILE_NUMBERS = [1e308, -1e308, 2 ** 63, 2 ** 64 + 1, -(2 ** 63) - 1, -1, -1e9, 0, 1e-320, 1e30,
                   float("nan"), float("inf"), float("-inf"), "1e999", "-1e999", 3.5, 2 ** 31, -(2 ** 31) - 1]
WRONG_TYPES = ["str", 7, 1.5, [], {}, None, True, [1, 2], {"a": 1}]


# ----------------------------------------------------------------------------------------------------- JSON


def walk(rng, root, want=None, tries=60):
    """A random path into `root` ([] = the root), descending with probability 0.75 at each node; with `want`
    (a predicate on the value) a path whose value satisfies it, or None."""
    for _ in range(tries):
        path, node = [], root
        while isinstance(node, (dict, list)) and node and rng.random() < 0.8:
            key = rng.choice(list(node.keys())) if isinstance(node, dict) else rng.randrange(len(node))
            path.append(key)
            node = node[key]
        if path and (want is None or want(node)):
            return path
    return None


def get(root, path):
    for k in path:
        root = root[k]
    return root


def put(root, path, value):
    get(root, path[:-1])[path[-1]] = value


def path_name(path):
    return "".join(f"[{k}]" if isinstance(k, int) else f".{k}" for k in path) or "<root>"


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def dumps(doc):
    """JSON text; the string markers "<<1e999>>" become bare tokens (Python cannot write them)."""
    text = json.dumps(doc, allow_nan=True)
    return re.sub(r'"<<([^"<>]*)>>"', r"\1", text)


def bare(v):
    return f"<<{v}>>" if isinstance(v, str) and re.fullmatch(r"-?1e999", v) else v


def json_mutations(structure_keys):
    """Operators on a parsed JSON document: each returns (new text, description) or None when it does not
    apply. `structure_keys` are id-like keys that get hostile strings."""

    def delete_field(rng, doc):
        p = walk(rng, doc)
        if not p:
            return None
        parent = get(doc, p[:-1])
        del parent[p[-1]]
        return dumps(doc), f"delete {path_name(p)}"

    def wrong_type(rng, doc):
        p = walk(rng, doc)
        if not p:
            return None
        old = get(doc, p)
        choices = [v for v in WRONG_TYPES if type(v) is not type(old)]
        v = rng.choice(choices)
        put(doc, p, copy.deepcopy(v))
        return dumps(doc), f"{path_name(p)} = {json.dumps(v)}"

    def bad_number(rng, doc):
        p = walk(rng, doc, is_number)
        if p is None:
            return None
        v = rng.choice(HOSTILE_NUMBERS)
        put(doc, p, bare(v))
        return dumps(doc), f"{path_name(p)} = {v!r}"

    def hostile_string(rng, doc):
        paths = []

        def collect(node, path):
            if isinstance(node, dict):
                for k, v in node.items():
                    if k in structure_keys and not isinstance(v, (dict, list)):
                        paths.append(path + [k])
                    collect(v, path + [k])
            elif isinstance(node, list):
                for i, v in enumerate(node[:4]):
                    collect(v, path + [i])

        collect(doc, [])
        if not paths:
            p = walk(rng, doc, lambda v: isinstance(v, str))
            if p is None:
                return None
        else:
            p = rng.choice(paths)
        v = rng.choice(HOSTILE_IDS)
        put(doc, p, bare(v))
        shown = v if len(v) < 40 else v[:12] + f"...({len(v)} chars)"
        return dumps(doc), f"{path_name(p)} = {shown!r}"

    def duplicate_record(rng, doc):
        p = walk(rng, doc, lambda v: isinstance(v, list) and v and isinstance(v[0], dict))
        if p is None:
            return None
        arr = get(doc, p)
        i = rng.randrange(len(arr))
        arr.insert(rng.randrange(len(arr) + 1), copy.deepcopy(arr[i]))
        return dumps(doc), f"duplicate {path_name(p)}[{i}]"

    def duplicate_key(rng, doc):
        p = walk(rng, doc, lambda v: isinstance(v, dict) and v)
        if p is None:
            return None
        obj = get(doc, p)
        key = rng.choice(list(obj.keys()))
        marker = "__dup_marker__"
        obj[marker] = 0
        text = dumps(doc)
        other = json.dumps(rng.choice(WRONG_TYPES))
        text = text.replace(json.dumps(marker) + ": 0", json.dumps(key) + ": " + other, 1)
        return text, f"duplicate key {path_name(p + [key])} = {other}"

    def empty_container(rng, doc):
        p = walk(rng, doc, lambda v: isinstance(v, (dict, list)) and v)
        if p is None:
            return None
        put(doc, p, type(get(doc, p))())
        return dumps(doc), f"{path_name(p)} emptied"

    def extra_field(rng, doc):
        p = walk(rng, doc, lambda v: isinstance(v, dict))
        if p is None:
            return None
        get(doc, p)["unexpected_" + str(rng.randrange(100))] = rng.choice(WRONG_TYPES)
        return dumps(doc), f"unknown key added at {path_name(p)}"

    return [delete_field, wrong_type, bad_number, hostile_string, duplicate_record, duplicate_key,
            empty_container, extra_field]


def byte_mutations():
    """Operators on the raw bytes (after gunzip for .gz files): (new bytes, description) or None."""

    def flip(rng, data):
        if not data:
            return None
        b = bytearray(data)
        n = rng.choice([1, 1, 2, 8])
        at = [rng.randrange(len(b)) for _ in range(n)]
        for i in at:
            b[i] ^= 1 << rng.randrange(8)
        return bytes(b), f"{n} bit flip(s) at {sorted(at)[:3]}"

    def truncate(rng, data):
        if not data:
            return None
        n = rng.randrange(len(data))
        return data[:n], f"truncated to {n} of {len(data)} bytes"

    def garbage(rng, data):
        return data + bytes(rng.randrange(256) for _ in range(rng.randrange(1, 40))), "garbage appended"

    def empty(rng, data):
        return rng.choice([b"", b"null", b"[]", b"{}", b"\xff\xfe", b" "]), "replaced by a tiny document"

    def not_utf8(rng, data):
        quotes = [m.start() for m in re.finditer(rb'"[A-Za-z]', data)]
        if not quotes:
            return None
        i = rng.choice(quotes) + 1
        return data[:i] + b"\xc3\x28\xff" + data[i:], f"invalid UTF-8 inside a string at byte {i}"

    return [flip, truncate, garbage, empty, not_utf8]


def gz(data):
    return gzip.compress(data, mtime=0)


def gzip_mutations():
    """Operators on the compressed bytes of a .json.gz file."""

    def flip_compressed(rng, raw):
        b = bytearray(raw)
        i = rng.randrange(len(b))
        b[i] ^= 1 << rng.randrange(8)
        return bytes(b), f"bit flip in the gzip stream at {i}"

    def truncate_compressed(rng, raw):
        n = rng.randrange(len(raw))
        return raw[:n], f"gzip truncated to {n} of {len(raw)} bytes"

    def trailing(rng, raw):
        return raw + rng.choice([b"\x00", b"junk", raw]), "bytes after the gzip member"

    def empty_gzip(rng, raw):
        return rng.choice([b"", gz(b""), b"\x1f\x8b"]), "empty or header-only gzip"

    return [flip_compressed, truncate_compressed, trailing, empty_gzip]


# ------------------------------------------------------------------------------------------------------ glb


def glb_chunks(data):
    """(json_start, json_len, bin_start, bin_len) of a GLB."""
    jlen = struct.unpack_from("<I", data, 12)[0]
    bstart = 20 + jlen + 8
    blen = struct.unpack_from("<I", data, 20 + jlen)[0] if len(data) >= 20 + jlen + 8 else 0
    return 20, jlen, bstart, blen


def glb_with_json(data, text):
    _, jlen, bstart, _ = glb_chunks(data)
    body = text.encode() if isinstance(text, str) else text
    body += b" " * ((4 - len(body) % 4) % 4)
    rest = data[20 + jlen:]
    out = data[:12] + struct.pack("<I", len(body)) + data[16:20] + body + rest
    return out[:8] + struct.pack("<I", len(out)) + out[12:]


def glb_mutations():
    def truncate(rng, data):
        n = rng.randrange(len(data))
        return data[:n], f"truncated to {n} of {len(data)} bytes"

    def flip_within(rng, data, start, length, counts):
        b = bytearray(data)
        at = [start + rng.randrange(length) for _ in range(rng.choice(counts))]
        for i in at:
            b[i] ^= 1 << rng.randrange(8)
        return bytes(b), at

    def flip_json_chunk(rng, data):
        s, n, _, _ = glb_chunks(data)
        out, at = flip_within(rng, data, s, n, [1, 2, 4])
        return out, f"bit flips in the JSON chunk at {at}"

    def flip_bin_chunk(rng, data):
        _, _, bs, bn = glb_chunks(data)
        out, at = flip_within(rng, data, bs, bn, [1, 4, 32])
        return out, f"{len(at)} bit flips in the BIN chunk"

    def header(rng, data):
        b = bytearray(data)
        field = rng.choice([(0, "magic"), (4, "version"), (8, "length"), (12, "JSON chunk length"),
                            (16, "JSON chunk type")])
        v = rng.choice([0, 1, 0xFFFFFFFF, len(data) * 2, 7])
        struct.pack_into("<I", b, field[0], v)
        return bytes(b), f"header {field[1]} = {v}"

    def bin_length(rng, data):
        _, jlen, _, _ = glb_chunks(data)
        b = bytearray(data)
        v = rng.choice([0, 3, 0xFFFFFFF0, len(data)])
        struct.pack_into("<I", b, 20 + jlen, v)
        return bytes(b), f"BIN chunk length = {v}"

    def gltf_json(rng, data):
        s, n, _, _ = glb_chunks(data)
        doc = json.loads(data[s:s + n])
        op = rng.choice(json_mutations({"buffer", "bufferView", "accessor", "count", "byteOffset",
                                        "byteLength", "mesh", "material", "index", "source"}))
        r = op(rng, doc)
        if r is None:
            return None
        return glb_with_json(data, r[0]), "glTF JSON: " + r[1]

    return [truncate, flip_json_chunk, flip_bin_chunk, header, bin_length, gltf_json, gltf_json, flip_bin_chunk]


# ---------------------------------------------------------------------------------------------------- kinds

EPISODE_KEYS = {"episode_id", "trajectory_id", "scene_id", "object_category", "instruction_text"}
SCENE_KEYS = {"id", "room_id", "category", "name", "label", "first_triangle", "type"}
GRAPH_KEYS = {"scene_id", "id", "from", "to", "node", "a", "b"}


def kind_table():
    """file kind -> (mutated file, gzip?, operators, commands to run, weight)."""
    j_ep = json_mutations(EPISODE_KEYS)
    return {
        "vln_episodes_gz": (VLN_GZ, True, j_ep + byte_mutations() + gzip_mutations(),
                            [[EVAL_VLN], [SHOW_EP], [SWAP], [EVAL_VLN, SHOW_OUTCOMES]], 40),
        "vln_episodes_json": (VLN_JSON, False, j_ep + byte_mutations(), [[EVAL_PLAIN]], 30),
        "vln_gt_gz": (GT_GZ, True, json_mutations({"locations"}) + byte_mutations() + gzip_mutations(),
                      [[EVAL_VLN], [SHOW_EP], [SWAP]], 30),
        "scene_json": (f"{SCENE_DIR}/{SCENE}.scene.json", False, json_mutations(SCENE_KEYS) + byte_mutations(),
                       [[EVAL_VLN], [SHOW_PLAN], [EVAL_OBJNAV]], 30),
        "glb": (f"{SCENE_DIR}/{SCENE}.glb", False, glb_mutations(), [[EVAL_VLN], [SHOW_PLAN]], 30),
        "navmesh": (f"{SCENE_DIR}/{SCENE}.navmesh", False, byte_mutations()[:4], [[EVAL_VLN], [EVAL_GRAPH]], 20),
        "navgraph": (f"{SCENE_DIR}/{SCENE}.navgraph.json", False, json_mutations(GRAPH_KEYS) + byte_mutations(),
                     [[EVAL_GRAPH], [SHOW_PLAN]], 20),
        "vln_episode_ids": (VLN_GZ, True, [], [], 20),
        "objectnav_episodes_gz": (OBJNAV_GZ, True, j_ep + byte_mutations() + gzip_mutations()[:2],
                                  [[EVAL_OBJNAV]], 30),
    }


def hostile_ids(rng, base):
    """An episode_id, trajectory_id or scene_id of val_unseen set to a hostile string; a changed episode_id is
    changed in the _gt file too, so that the id itself reaches the commands (file names, figures)."""
    doc = json.loads(gzip.decompress(open(os.path.join(base, VLN_GZ), "rb").read()))
    gt = json.loads(gzip.decompress(open(os.path.join(base, GT_GZ), "rb").read()))
    ep = doc["episodes"][rng.randrange(len(doc["episodes"]))]
    field = rng.choice(["episode_id", "episode_id", "episode_id", "trajectory_id", "scene_id"])
    v = rng.choice(HOSTILE_IDS + ["synth/synth_000001/synth_000001.glb", "2", 2, -5, "a b", "ü/ß"])
    old, record = ep[field], ep["episode_id"]
    ep[field] = v
    files = {VLN_GZ: gz(dumps(doc).encode())}
    if field == "episode_id":
        gt[str(v)] = gt.pop(str(old))
        files[GT_GZ] = gz(dumps(gt).encode())
    shown = v if not isinstance(v, str) or len(v) < 40 else v[:12] + f"...({len(v)} chars)"
    choices = [[EVAL_VLN, SHOW_OUTCOMES], [EVAL_VLN, SHOW_OUTCOMES], [SWAP]]
    if field == "episode_id" and "\0" not in str(v):  # an argument cannot hold a NUL
        choices.append([[str(v) if a == "1" else a for a in SHOW_EP]])
    commands = rng.choice(choices)
    return files, f"episode {record}: {field} = {shown!r}" + (" (and its _gt key)" if field == "episode_id" else ""), commands


def mutate(rng, kind, base):
    """({file: mutated bytes}, description, commands) for one case of `kind`."""
    if kind == "vln_episode_ids":
        return hostile_ids(rng, base)
    path, is_gz, ops, commands, _ = kind_table()[kind]
    raw = open(os.path.join(base, path), "rb").read()
    plain = gzip.decompress(raw) if is_gz else raw
    for _ in range(20):
        op = rng.choice(ops)
        name = op.__name__
        if name in {f.__name__ for f in gzip_mutations()}:
            r = op(rng, raw)
            out = r and r[0]
        elif name in {f.__name__ for f in byte_mutations()} and kind != "glb":
            r = op(rng, plain)
            out = r and (gz(r[0]) if is_gz else r[0])
        elif kind == "glb":
            r = op(rng, raw)
            out = r and r[0]
        else:
            r = op(rng, json.loads(plain))
            out = r and (gz(r[0].encode()) if is_gz else r[0].encode())
        if r is not None and out != raw:
            return {path: out}, f"{name}: {r[1]}", rng.choice(commands)
    raise RuntimeError(f"no mutation applied for {kind}")


# ------------------------------------------------------------------------------------------------- running

PROGRESS = re.compile(r"^[\w -]+: \d+/\d+ \(\d+%\)")


def outputs_of(command):
    """The file or folder a command writes (its --out, or the eval run folder)."""
    if "--run" in command:
        return "d/results/" + command[command.index("--run") + 1] + "/"
    return command[command.index("--out") + 1]


def snapshot(root):
    out = {}
    for dirpath, _, files in os.walk(root):
        for f in files:
            p = os.path.join(dirpath, f)
            st = os.lstat(p)
            out[os.path.relpath(p, root)] = (st.st_size, st.st_mtime_ns)
    return out


def names_file(line, rel):
    """The error line names `rel` (as the command was given it, absolute, or normalised)."""
    forms = {rel, os.path.normpath(rel)}
    return any(f in line for f in forms) or (os.path.basename(rel) in line and "/" + os.path.basename(rel) in line)


def run_case(args, i, kind, case_dir):
    rng = random.Random(f"{args.seed}:{i}:{kind}")
    files, what, commands = mutate(rng, kind, args.base)
    rel = kind_table()[kind][0]
    shutil.copytree(args.base, case_dir, symlinks=True)
    for path, data in files.items():
        with open(os.path.join(case_dir, path), "wb") as f:
            f.write(data)
    before = snapshot(case_dir)
    rc, err, cmd, elapsed = 0, "", [], 0.0
    for c in commands:
        cmd = [args.bin, "--threads", "1", "--log-level", "warn"] + c
        t0 = time.monotonic()
        try:
            p = subprocess.run(cmd, cwd=case_dir, capture_output=True, timeout=args.timeout)
            rc, err = p.returncode, p.stderr.decode("utf-8", "replace")
        except subprocess.TimeoutExpired as e:
            rc, err = "timeout", (e.stderr or b"").decode("utf-8", "replace")
        elapsed += time.monotonic() - t0
        if rc != 0:
            break
    after = snapshot(case_dir)
    lines = [ln for ln in err.splitlines() if ln.strip() and not PROGRESS.match(ln)]
    errors = [ln for ln in lines if ln.startswith("error:")]
    new = sorted(p for p in after if before.get(p) != after[p])
    problems = []
    temps = [p for p in after if ".tmp." in os.path.basename(p)]
    if temps:
        problems.append(f"temporary files left: {temps[:3]}")
    outside = [p for p in new if not p.startswith(OUTPUTS) and not DERIVED.match(p)]
    if outside:
        problems.append(f"wrote outside its outputs: {outside[:3]}")
    if rc == 0:
        outcome = "accepted"
    elif rc == "timeout":
        outcome = "finding"
        problems.append(f"timeout after {args.timeout} s")
    elif rc < 0 or rc > 128:
        outcome = "finding"
        problems.append(f"killed by signal {-rc if rc < 0 else rc - 128}")
    elif rc != 2:
        outcome = "finding"
        problems.append(f"exit status {rc}")
    elif len(errors) != 1 or len(lines) != 1:
        outcome = "finding"
        problems.append(f"{len(errors)} error lines, {len(lines)} stderr lines")
    elif not any(names_file(errors[0], f) for f in files):
        outcome = "finding"
        problems.append("the error line does not name the mutated file")
    else:
        outcome = "rejected"
    # The last command failed: nothing of its outputs may have been written.
    if rc != 0:
        half = [p for p in new if p.startswith(outputs_of(commands[-1]))]
        if half:
            problems.append(f"a failed command left output: {half[:3]}")
    if problems:
        outcome = "finding"
    return {
        "case": i, "kind": kind, "file": rel, "mutation": what, "outcome": outcome, "exit": rc,
        "command": "rvinav " + " ; rvinav ".join(" ".join(c) for c in commands),
        "stderr": lines[-3:], "problems": problems, "seconds": round(elapsed, 2),
    }


def check_commands(args, cases_dir):
    """Every command must succeed on the clean data root, or its cases say nothing."""
    seen = []
    for _, _, _, commands, _ in kind_table().values():
        for c in commands:
            if c not in seen:
                seen.append(c)
    case_dir = os.path.join(cases_dir, "clean")
    shutil.copytree(args.base, case_dir, symlinks=True)
    for c in seen:
        for cmd in c:
            p = subprocess.run([args.bin, "--threads", "1", "--log-level", "warn"] + cmd, cwd=case_dir,
                               capture_output=True, timeout=args.timeout)
            if p.returncode != 0:
                sys.exit(f"mutation_cases: on the clean data root `rvinav {' '.join(cmd)}` exited {p.returncode}: "
                         + p.stderr.decode("utf-8", "replace")[-500:])
    shutil.rmtree(case_dir)


def schedule(seed, cases):
    """Kinds in proportion to their weights, interleaved, deterministic."""
    table = kind_table()
    total = sum(t[4] for t in table.values())
    order = []
    for kind, t in table.items():
        order += [kind] * max(1, round(cases * t[4] / total))
    random.Random(seed).shuffle(order)
    return order


def summarise(results):
    kinds = sorted({r["kind"] for r in results})
    rows = []
    for k in kinds + ["all"]:
        rs = [r for r in results if k in ("all", r["kind"])]
        rows.append({"kind": k, "cases": len(rs),
                     "accepted": sum(r["outcome"] == "accepted" for r in rs),
                     "rejected": sum(r["outcome"] == "rejected" for r in rs),
                     "findings": sum(r["outcome"] == "finding" for r in rs)})
    return rows


def markdown(rows, results, command):
    out = [f"Command: `{command}`", "", "| file kind | cases | accepted (exit 0) | rejected naming the file (exit 2) | findings |",
           "| --- | --- | --- | --- | --- |"]
    out += [f"| {r['kind']} | {r['cases']} | {r['accepted']} | {r['rejected']} | {r['findings']} |" for r in rows]
    for title, outcome in (("Findings", "finding"), ("Accepted", "accepted")):
        out += ["", f"## {title}", ""]
        for r in results:
            if r["outcome"] == outcome:
                tail = "; ".join(r["problems"]) + (" | " + r["stderr"][-1][:300] if r["stderr"] else "")
                out.append(f"- case {r['case']} {r['kind']} ({r['mutation'][:160]}), `{r['command'][:120]}`: "
                           f"exit {r['exit']} {tail}")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--base", required=True, help="clean data root (holds d/)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cases", type=int, default=260)
    ap.add_argument("--timeout", type=int, default=120)
    ap.add_argument("--keep", action="store_true", help="keep every case folder, not only findings")
    args = ap.parse_args()
    args.bin = os.path.abspath(args.bin)
    cases_dir = os.path.join(args.out, "cases")
    shutil.rmtree(cases_dir, ignore_errors=True)
    os.makedirs(cases_dir)
    check_commands(args, cases_dir)
    results = []
    for i, kind in enumerate(schedule(args.seed, args.cases)):
        case_dir = os.path.join(cases_dir, f"{i:03d}_{kind}")
        r = run_case(args, i, kind, case_dir)
        results.append(r)
        print(f"{i:3d} {kind:22s} {r['outcome']:9s} exit {str(r['exit']):7s} {r['seconds']:5.1f} s {r['mutation'][:70]}",
              flush=True)
        if r["outcome"] != "finding" and not args.keep:
            shutil.rmtree(case_dir)
    rows = summarise(results)
    command = " ".join(sys.argv[1:])
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump({"seed": args.seed, "rows": rows, "cases": results}, f, indent=1)
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write(markdown(rows, results, "scripts/mutation_run.sh --seed %d --cases %d" % (args.seed, args.cases)))
    print(f"\n{'file kind':22s} {'cases':>5s} {'accepted':>8s} {'rejected':>8s} {'findings':>8s}")
    for r in rows:
        print(f"{r['kind']:22s} {r['cases']:5d} {r['accepted']:8d} {r['rejected']:8d} {r['findings']:8d}")
    print(f"\nwrote {args.out}/summary.json and {args.out}/summary.md")
    return 1 if rows[-1]["findings"] else 0


if __name__ == "__main__":
    sys.exit(main())
