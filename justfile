# Short names for the project's commands. Every recipe is a plain cargo command too
# (shown after each name): `just` itself is optional (`cargo install just`).

# List the recipes.
default:
    @just --list

# The main job: every stage's pictures into out/ with out/index.html.  (cargo run --release)
tour *ARGS:
    cargo run --release -- tour {{ARGS}}

# Render one image: `just render --scene whitted --spp 16`.  (cargo run --release -- render ...)
render *ARGS:
    cargo run --release -- render {{ARGS}}

# Render with one stage: `just stage debug --aov normals`.  (cargo run --release -- render --stage ...)
stage NAME *ARGS:
    cargo run --release -- render --stage {{NAME}} {{ARGS}}

# The whole test suite, as CI runs it.  (cargo test --workspace)
test:
    cargo test --workspace

# Formatting, lints and tests: exactly what CI runs.  (bash .ci/run)
ci:
    bash .ci/run

# Re-record the image snapshots, then look at the new PNGs in tests/snapshots/ before committing.
snap:
    INSTA_UPDATE=always INSTA_FORCE_PASS=1 cargo test -p pt-tests --test snapshots

# Ray-throughput benchmarks (criterion; median in target/criterion).  (cargo bench -p pt-core)
bench:
    cargo bench -p pt-core --bench rays

# --- Lecture 2: Whitted (lectures/02-whitted.md) ---

# Lecture 2, predict then look: mirrors and glass at depth 3 and 10 (16 spp, 4 light samples)
# into out/exercises/ as PNG (to look at) and PFM (to measure), then pt compare's metrics of
# depth 3 against depth 10 and a difference image per scene.
# (pt render --stage whitted --scene S --max-depth D --out F; pt compare A B --diff D)
exercise-whitted-depth:
    mkdir -p out/exercises
    for s in mirrors glass; do for d in 3 10; do for f in png pfm; do cargo run --release -q -- render --stage whitted --scene $s --max-depth $d --spp 16 --light-samples 4 --out out/exercises/$s-d$d.$f || exit 1; done; done; echo "$s, depth 3 against depth 10:"; cargo run --release -q -- compare out/exercises/$s-d3.pfm out/exercises/$s-d10.pfm --diff out/exercises/$s-d3-vs-d10.png || exit 1; done
