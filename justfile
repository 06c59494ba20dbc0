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

# One lecture's figures and table.md into out/STAGE/: `just figures mc-estimator [--quick]`.  (cargo run --release -- figures STAGE)
figures STAGE *ARGS:
    cargo run --release -- figures {{STAGE}} {{ARGS}}

# One stage's tests, e.g. after an exercise: `just check mc-estimator`.  (cargo test -p STAGE; mc-estimator also: cargo test -p pt-core --lib -- sampling material)
check STAGE:
    cargo test -p {{STAGE}}
    if [ "{{STAGE}}" = mc-estimator ]; then cargo test -p pt-core --lib -- sampling material; fi

# The student tree in ../pt-student: every exercise body replaced by todo!.  (cargo run -p xtask -- student ../pt-student)
student:
    cargo run -p xtask -- student ../pt-student

# Rewrite the code blocks of lectures/*.md from the anchored source.  (cargo run -p xtask -- lectures)
lectures:
    cargo run -p xtask -- lectures

# Lecture 1, predict then measure: RMSE of uniform and env on env-sun at 16 and 64 spp.  (pt render ... --out out/exercises/...; pt compare A REF)
exercise-convergence:
    mkdir -p out/exercises
    cargo run --release -- render --stage mc-estimator --scene env-sun --width 128 --height 96 --strategy mis --spp 1024 --seed 1 --out out/exercises/env-sun-reference.pfm
    for s in uniform env; do for n in 16 64; do cargo run --release -q -- render --stage mc-estimator --scene env-sun --width 128 --height 96 --strategy $s --spp $n --out out/exercises/env-sun-$s-$n.pfm && echo "$s $n spp:" && cargo run --release -q -- compare out/exercises/env-sun-$s-$n.pfm out/exercises/env-sun-reference.pfm || exit 1; done; done

# Lecture 1, predict then measure: bsdf, light-solid-angle and mis on glossy-lights into out/exercises/.  (pt render --scene glossy-lights --strategy S ...)
exercise-glossy:
    mkdir -p out/exercises
    for s in bsdf light-solid-angle mis; do cargo run --release -q -- render --stage mc-estimator --scene glossy-lights --spp 16 --strategy $s --out out/exercises/glossy-lights-$s.png || exit 1; done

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
