#!/usr/bin/env bash
# shadetree's packets of PACKET rays (8 unless set; `Accel::closest_packet`,
# `Accel::occluded_packet`) against Embree 4's 16-ray packets and both single-ray paths, on
# the embree-compare harness's rays, in one run: rounds alternate an Embree pass (single +
# 16-ray packets) and a shadetree pass (single + packets). The harness itself only knows
# single rays, so this builds a copy of it under target/embree-compare/packets/ with a
# packet pass added (nothing outside target/ is written). Packets are consecutive rays of a
# file, as Embree's are: neighbouring pixels in a row, the shadow rays of neighbouring hits,
# the AO rays of one hit per 8 rays.
#
# Needs one `../shared/bench/embree-compare/run.sh` from the project root first (rays, venv,
# harness crate). Knobs: PACKET (8) ROUNDS (3) REPS (3) MESHES (bunny bunny_x4) THREADS (1,2).
set -euo pipefail
W="target/embree-compare"
[ -f "$W/harness/Cargo.toml" ] && [ -d "$W/data/rays" ] ||
  { echo "no $W/harness or $W/data: run ../shared/bench/embree-compare/run.sh first" >&2; exit 2; }
P="$W/packets"
mkdir -p "$P/src"
cp "$W/harness/Cargo.toml" "$W/harness/Cargo.lock" "$P/"
cp "$W"/harness/src/*.rs "$P/src/"
# Packets are comparison-only code: the copy's shadetree dependency turns the feature on.
sed -i 's|^shadetree = { path = \(.*\) }$|shadetree = { path = \1, features = ["compare"] }|' "$P/Cargo.toml"
grep -q '^shadetree = .*"compare"' "$P/Cargo.toml" ||
  { echo "packet-compare: the harness's shadetree dependency has another form: update this script" >&2; exit 2; }
N="${PACKET:-8}"
python3 - "$P/src" "$N" <<'EOF'
import pathlib, sys
src = pathlib.Path(sys.argv[1])
n = int(sys.argv[2])

def insert(path, anchor, text, after=True):
    s = (src / path).read_text()
    if anchor not in s:
        sys.exit(f"packet-compare: {path} has no `{anchor}`: the harness changed, update this script")
    i = s.index(anchor) + (len(anchor) if after else 0)
    (src / path).write_text(s[:i] + text + s[i:])

insert("project.rs", "use shadetree::trace::Ray;", f"""

/// Rays per shadetree packet.
pub const PACKET: usize = {n};

/// Closest hits of `PACKET` consecutive records.
#[inline(always)]
pub fn closest_packet(a: &Accel, r: &[[f32; 7]]) -> [Option<(f32, u32)>; PACKET] {{
    a.closest_packet(&std::array::from_fn(|i| ray(&r[i]))).map(|h| h.map(|h| (h.t, h.triangle)))
}}

/// Occlusion of `PACKET` consecutive records.
#[inline(always)]
pub fn occluded_packet(a: &Accel, r: &[[f32; 7]]) -> [bool; PACKET] {{
    a.occluded_packet(&std::array::from_fn(|i| ray(&r[i])))
}}
""")
insert("main.rs", "/// Embree 16-wide packets", """/// shadetree packets of `project::PACKET` consecutive rays (a short tail ray by ray).
fn pass_packets(st: &Shadetree, rays: &[[f32; 7]], primary: bool) -> (u64, f64) {
    const N: usize = project::PACKET;
    rays.par_chunks(CHUNK).map(|c| {
        let (mut h, mut s) = (0u64, 0f64);
        for p in c.chunks(N) {
            if p.len() < N {
                let (a, b) = pass(st, p, primary);
                h += a; s += b;
            } else if primary {
                for (t, _) in project::closest_packet(&st.0, p).into_iter().flatten() { h += 1; s += t as f64; }
            } else {
                h += project::occluded_packet(&st.0, p).into_iter().filter(|o| *o).count() as u64;
            }
        }
        (h, s)
    }).reduce(|| (0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1))
}

""", after=False)
insert("main.rs", 'timed(&pool, nt, reps, rs.len(), p, || pass(&st, rs, p))));', """
                        out.push(format!("\\"packet_{cls}_t{nt}\\":{}", timed(&pool, nt, reps, rs.len(), p, || pass_packets(&st, rs, p))));""")
EOF
cargo build --release -q --manifest-path "$P/Cargo.toml" --target-dir "$P/target"
BIN="$P/target/release/embree-compare"
EMB="$(ls "$W"/venv/lib/python3*/site-packages/embreex.libs/libembree4* | head -1)"
for mesh in ${MESHES:-bunny bunny_x4}; do
  for _ in $(seq "${ROUNDS:-3}"); do
    for mode in embree shadetree; do
      echo "$mesh $(THREADS="${THREADS:-1,2}" "$BIN" "$W/data" "$mesh" "$EMB" "$mode" "${REPS:-3}")"
    done
  done
done | python3 -c '
import json, statistics, sys
runs = {}
for line in sys.stdin:
    mesh, record = line.split(" ", 1)
    r = json.loads(record)
    for key, value in r.items():
        if isinstance(value, dict):
            runs.setdefault((mesh, r["mode"], key), []).append(value["cpu_mrays"])
med = lambda k: statistics.median(runs[k]) if k in runs else float("nan")
print("cpu Mrays/s per thread, medians of rounds; packets: Embree 16 rays, shadetree '"$N"'")
print("| mesh | rays | Embree single | Embree packet | shadetree single | shadetree packet | packet / Embree packet | packet / shadetree single |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for mesh in dict.fromkeys(m for m, _, _ in runs):
    for key in [k for m, mode, k in runs if m == mesh and mode == "embree" and not k.startswith("p16_")]:
        es, ep = med((mesh, "embree", key)), med((mesh, "embree", "p16_" + key))
        ss, sp = med((mesh, "shadetree", key)), med((mesh, "shadetree", "packet_" + key))
        print(f"| {mesh} | {key} | {es:.2f} | {ep:.2f} | {ss:.2f} | {sp:.2f} | {sp / ep:.3f} | {sp / ss:.3f} |")
'
