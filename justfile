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

# One stage's tests after its lecture's exercises: `just check mc-estimator`. The stage's crate, then the shared suites for the stages up to it (needs no later lecture's exercise).  (cargo test -p STAGE; PT_CHECK_UP_TO=STAGE cargo test -p pt-tests --test known_answers --test agreement --test determinism --test energy)
check STAGE:
    cargo test -p {{STAGE}}
    PT_CHECK_UP_TO={{STAGE}} cargo test -p pt-tests --test known_answers --test agreement --test determinism --test energy

# The student tree in ../pt-student: every exercise body replaced by todo! (`--solved-up-to N` keeps those of lectures 1..N).  (cargo run -p xtask -- student ../pt-student [--solved-up-to N])
student *ARGS:
    cargo run -p xtask -- student ../pt-student {{ARGS}}

# The student tree with every exercise stripped passes fmt and clippy -D warnings (a step of `just ci`).  (bash .ci/student-check)
student-check:
    bash .ci/student-check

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

# The lectures as a book in out/book/ (mdBook 0.5, `cargo install mdbook --locked`): chapters lectures/*.md as SUMMARY.md lists them, with the figures `just figures STAGE` wrote into out/STAGE/.  (mdbook build, after copying the lectures and their figures into target/book-src/)
book:
    #!/usr/bin/env bash
    set -euo pipefail
    if ! command -v mdbook > /dev/null; then
        echo "just book: mdbook is not installed. Get it with 'cargo install mdbook --locked' (the book is built with mdBook 0.5), then run 'just book' again." >&2
        exit 1
    fi
    rm -rf target/book-src
    mkdir -p target/book-src
    cp lectures/*.md target/book-src/
    # The lectures link their figures as ../out/STAGE/NAME.png; the book has them in figures/.
    sed -i 's#](\.\./out/#](figures/#g' target/book-src/*.md
    missing=()
    for figure in $(grep -oh '](\.\./out/[^)]*\.png)' lectures/*.md | sed 's#^](\.\./out/##; s#)$##' | sort -u); do
        if [ -f "out/$figure" ]; then
            mkdir -p "target/book-src/figures/$(dirname "$figure")"
            cp "out/$figure" "target/book-src/figures/$figure"
        else
            missing+=("${figure%%/*}")
        fi
    done
    mdbook build
    if [ ${#missing[@]} -gt 0 ]; then
        stages=$(printf '%s\n' "${missing[@]}" | sort | uniq -c | awk '{ printf " %s (%d)", $2, $1 }')
        echo "just book: figures not yet made, shown as broken images:$stages; 'just figures STAGE' (or 'just figures STAGE --quick') makes them" >&2
    fi
    echo "the book: out/book/index.html"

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

# Renders at 16 spp with 4 light samples into out/exercises/, as PNG to look at and PFM to
# measure, and writes out/exercises/<scene>-d3-vs-d10.png, where the two depths differ.
# Lecture 2, predict then look: mirrors and glass at depth 3 and 10 and pt compare between them.  (pt render --stage whitted --max-depth D ...; pt compare A B --diff D)
exercise-whitted-depth:
    mkdir -p out/exercises
    for s in mirrors glass; do for d in 3 10; do for f in png pfm; do cargo run --release -q -- render --stage whitted --scene $s --max-depth $d --spp 16 --light-samples 4 --out out/exercises/$s-d$d.$f || exit 1; done; done; echo "$s, depth 3 against depth 10:"; cargo run --release -q -- compare out/exercises/$s-d3.pfm out/exercises/$s-d10.pfm --diff out/exercises/$s-d3-vs-d10.png || exit 1; done

# ---- Lectures 3 and 4: recursive-pt and iterative-pt ----

# Lecture 3, predict then measure: Kajiya against direct + indirect on cornell at 64 spp: RMSE and seconds against a reference (direct + indirect at 1024 spp, seed 1).  (pt render ... --out out/exercises/...; pt compare A REF)
exercise-kajiya:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    size="--scene cornell --width 128 --height 128 --max-depth 8"
    cargo run --release -q -- render --stage recursive-pt --integrator direct-indirect $size --spp 1024 --seed 1 --out out/exercises/cornell-reference.pfm
    for i in kajiya direct-indirect; do
        cargo run --release -q -- render --stage recursive-pt --integrator $i $size --spp 64 --out out/exercises/cornell-$i.pfm
        echo "$i against the reference:"
        cargo run --release -q -- compare out/exercises/cornell-$i.pfm out/exercises/cornell-reference.pfm
    done

# Lecture 3, predict then measure: what the depth == 0 emission rule loses on cornell-spheres (difference in out/exercises/cornell-spheres-lost.png).  (pt render --emission RULE ...; pt compare --diff)
exercise-emission-rule:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    for rule in camera-only camera-and-specular; do
        cargo run --release -q -- render --stage recursive-pt --integrator direct-indirect --emission $rule --scene cornell-spheres --width 128 --height 128 --spp 64 --out out/exercises/cornell-spheres-$rule.pfm
    done
    echo "camera-only (a) against camera-and-specular (b):"
    cargo run --release -q -- compare out/exercises/cornell-spheres-camera-only.pfm out/exercises/cornell-spheres-camera-and-specular.pfm --diff out/exercises/cornell-spheres-lost.png

# Lecture 4, what's wrong with a loop with no exit: the bias of a depth cap D on furnace-closed (albedo 0.9, Le 1), measured against -a^(D+1)/(1-a).  (pt render --stage iterative-pt --scene furnace-closed:albedo=0.9 --max-depth D --stats ...)
exercise-depth-bias:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    echo "furnace-closed:albedo=0.9, 32x32 at 256 spp; with no depth cap every pixel is Le / (1 - a) = 10"
    printf "%5s %10s %10s %10s %10s %8s\n" D measured expected bias predicted seconds
    for d in 0 1 2 5 10 20 50; do
        json=out/exercises/furnace-closed-d$d.json
        cargo run --release -q -- render --stage iterative-pt --scene furnace-closed:albedo=0.9 --max-depth $d --spp 256 --stats $json --out out/exercises/furnace-closed-d$d.pfm > /dev/null
        flat=$(tr -d ' \n' < $json)
        mean=$(echo "$flat" | sed 's/.*"mean_rgb":\[\([^],]*\).*/\1/')
        seconds=$(echo "$flat" | sed 's/.*"seconds":\([^,}]*\).*/\1/')
        awk -v d=$d -v m=$mean -v s=$seconds 'BEGIN { a = 0.9; printf "%5d %10.4f %10.4f %+10.4f %+10.4f %8.3f\n", d, m, (1 - a^(d+1)) / (1 - a), m - 10, -a^(d+1) / (1 - a), s }'
    done

# Lecture 4, predict then measure: MIS, NEE only and BSDF only on glossy-lights and cornell at 64 spp: RMSE and seconds against MIS at 1024 spp.  (pt render --stage iterative-pt --sampling S ...; pt compare A REF)
exercise-sampling:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    for scene in glossy-lights:85 cornell:128; do
        height=${scene#*:}
        scene=${scene%:*}
        size="--scene $scene --width 128 --height $height --max-depth 8"
        cargo run --release -q -- render --stage iterative-pt $size --sampling mis --spp 1024 --seed 1 --out out/exercises/$scene-reference.pfm > /dev/null
        for s in mis nee bsdf; do
            echo "$scene, $s:"
            cargo run --release -q -- render --stage iterative-pt $size --sampling $s --spp 64 --out out/exercises/$scene-$s.pfm
            cargo run --release -q -- compare out/exercises/$scene-$s.pfm out/exercises/$scene-reference.pfm
        done
    done

# ---- Lecture 5: Russian roulette ----

# Lecture 5, predict then measure: the six roulette rules on cornell at equal time (3 s each, max depth 20), relMSE against seconds in out/exercises/roulette.png.  (pt bench --variant ... --time 3)
exercise-roulette:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    args=()
    for rule in none fixed:0.25 fixed:0.9 throughput lecture mitsuba; do
        args+=(--variant "russian-roulette --rr $rule --max-depth 20")
    done
    cargo run --release -q -- bench --scene cornell --width 128 --height 128 --time 3 --reference-spp 2048 "${args[@]}" --json out/exercises/roulette.json --plot out/exercises/roulette.png

# Lecture 5, find the bug: a glass sphere in a white furnace must render 1; the throughput rule against the lecture's literal q = 1 - max(beta).  (pt render --stage russian-roulette --scene furnace:material=glass --rr RULE --stats ...)
exercise-lecture-rule:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    echo "furnace:material=glass, 64x64 at 64 spp: every pixel should be 1"
    for rule in throughput lecture; do
        json=out/exercises/glass-$rule.json
        cargo run --release -q -- render --stage russian-roulette --scene furnace:material=glass --rr $rule --rr-min-depth 0 --max-depth 50 --spp 64 --stats $json --out out/exercises/glass-$rule.png > /dev/null
        mean=$(tr -d ' \n' < $json | sed 's/.*"mean_rgb":\[\([^],]*\).*/\1/')
        echo "$rule: image mean $mean"
    done

# Lecture 5, measure: which --rr-min-depth makes the throughput rule most efficient on cornell (2 s each, no depth cap)?  (pt bench --variant "russian-roulette --rr-min-depth N" ...)
exercise-rr-min-depth:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    args=()
    for n in 0 1 2 3 5 8; do
        args+=(--variant "russian-roulette --rr throughput --rr-min-depth $n")
    done
    cargo run --release -q -- bench --scene cornell --width 128 --height 128 --time 2 --reference-spp 2048 "${args[@]}" --json out/exercises/rr-min-depth.json

# ---- Lecture 6: path guiding ----

# Lecture 6, predict then measure: stage 5 against path guiding at equal time (8 s each, training included) on two-rooms, cornell-ceiling and cornell.  (pt reference --stage path-guiding ...; pt bench --variant ... --time 8 --clock cpu)
exercise-guiding:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    for scene in two-rooms:96 cornell-ceiling:128 cornell:128; do
        height=${scene#*:}
        scene=${scene%:*}
        size="--scene $scene --width 128 --height $height"
        cargo run --release -q -- reference --stage path-guiding $size --spp 8192 --out out/exercises/$scene-guided-reference.exr
        echo "$scene:"
        cargo run --release -q -- bench $size --time 8 --clock cpu --reference out/exercises/$scene-guided-reference.exr --variant "russian-roulette" --variant "russian-roulette --sampling bsdf" --variant "path-guiding" --json out/exercises/guiding-$scene.json
    done

# Lecture 6, tune: the BSDF fraction alpha of path guiding from 0.1 to 0.9 on cornell-ceiling at equal time (6 s each).  (pt bench --variant "path-guiding --bsdf-fraction A" ...)
exercise-alpha:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    size="--scene cornell-ceiling --width 128 --height 128"
    cargo run --release -q -- reference --stage path-guiding $size --spp 8192 --out out/exercises/cornell-ceiling-guided-reference.exr
    args=()
    for a in 0.1 0.25 0.5 0.75 0.9 1; do
        args+=(--variant "path-guiding --bsdf-fraction $a")
    done
    cargo run --release -q -- bench $size --time 6 --clock cpu --reference out/exercises/cornell-ceiling-guided-reference.exr "${args[@]}" --json out/exercises/alpha.json

# Lecture 6, tune: roulette by the learned radiance against the throughput rule, and from the first bounce, on two-rooms and cornell at equal time (8 s each).  (pt bench --variant "path-guiding --rr R" ...)
exercise-learned-roulette:
    #!/usr/bin/env bash
    set -euo pipefail
    mkdir -p out/exercises
    for scene in two-rooms:96 cornell:128; do
        height=${scene#*:}
        scene=${scene%:*}
        size="--scene $scene --width 128 --height $height"
        cargo run --release -q -- reference --stage path-guiding $size --spp 8192 --out out/exercises/$scene-guided-reference.exr
        echo "$scene:"
        cargo run --release -q -- bench $size --time 8 --clock cpu --reference out/exercises/$scene-guided-reference.exr --variant "path-guiding --rr throughput" --variant "path-guiding --rr learned" --variant "path-guiding --rr learned --rr-min-depth 1" --json out/exercises/learned-roulette-$scene.json
    done

# The hand-written BVH against the obvhs crate's wide BVH on cornell and a 1M-triangle mesh: rays/s and build time (bench/obvhs, outside the workspace).  (cargo run --release in bench/obvhs)
bvh-compare:
    cargo run --release -q --manifest-path bench/obvhs/Cargo.toml --target-dir target/bvh-compare

# Peer benchmark against Mitsuba 3 on cornell at equal time: seconds, MSE, efficiency table (installs Mitsuba into target/peer-venv; see bench/peer/README.md).  (python3 bench/peer/peer_bench.py)
peer-bench *ARGS:
    python3 bench/peer/peer_bench.py {{ARGS}}
