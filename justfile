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
