//! The cell-linked list and the kiddo k-d tree find exactly the brute-force pairs, and the
//! sort by cell moves every field of a particle with it.

use rand::{Rng, SeedableRng};
use ressac_core::neighbours::{brute_force_pairs, cell_list_pairs, kd_tree_pairs};
use ressac_core::{DVec2, DVec3};

#[test]
fn cell_list_and_kd_tree_find_the_brute_force_pairs_in_2d() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let points: Vec<DVec2> = (0..1500)
        .map(|_| DVec2::new(rng.gen_range(-0.3..0.7), rng.gen_range(0.0..0.4)))
        .collect();
    for radius in [0.01, 0.026, 0.05] {
        let brute = brute_force_pairs(&points, radius);
        assert!(brute.len() > 100, "test needs pairs ({})", brute.len());
        assert_eq!(
            cell_list_pairs(&points, radius),
            brute,
            "cell list, r = {radius}"
        );
        assert_eq!(
            kd_tree_pairs::<DVec2, 2>(&points, radius),
            brute,
            "k-d tree, r = {radius}"
        );
    }
}

#[test]
fn cell_list_and_kd_tree_find_the_brute_force_pairs_in_3d() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let points: Vec<DVec3> = (0..1200)
        .map(|_| {
            DVec3::new(
                rng.gen_range(0.0..0.3),
                rng.gen_range(0.0..0.2),
                rng.gen_range(0.0..0.25),
            )
        })
        .collect();
    let radius = 0.03;
    let brute = brute_force_pairs(&points, radius);
    assert!(brute.len() > 100);
    assert_eq!(cell_list_pairs(&points, radius), brute);
    assert_eq!(kd_tree_pairs::<DVec3, 3>(&points, radius), brute);
}

#[test]
fn a_lattice_has_the_expected_neighbour_count() {
    // On a square lattice of spacing 1, a radius of 2.6 holds 20 neighbours per point
    // (lattice points with 0 < i² + j² < 6.76).
    let points: Vec<DVec2> = (0..30)
        .flat_map(|i| (0..30).map(move |j| DVec2::new(i as f64, j as f64)))
        .collect();
    let pairs = cell_list_pairs(&points, 2.6);
    let centre = 15 * 30 + 15;
    let count = pairs
        .iter()
        .filter(|(a, b)| *a == centre || *b == centre)
        .count();
    assert_eq!(count, 20);
}

#[test]
fn a_large_set_sorted_by_cell_matches_the_k_d_tree() {
    // A large set (the sort is checked against an independent search).
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let points: Vec<DVec2> = (0..50_000)
        .map(|_| DVec2::new(rng.gen_range(0.0..1.0), rng.gen_range(0.0..0.5)))
        .collect();
    let radius = 0.004;
    let tree = kd_tree_pairs::<DVec2, 2>(&points, radius);
    assert!(tree.len() > 10_000, "test needs pairs ({})", tree.len());
    assert_eq!(cell_list_pairs(&points, radius), tree);
}

#[test]
fn a_large_permutation_moves_every_field_with_its_particle() {
    // A large set, shuffled: every field must follow its particle.
    use rand::seq::SliceRandom;
    let n = 40_000;
    let mut particles = ressac_core::particles::Particles::<DVec2>::default();
    for i in 0..n {
        let x = i as f64;
        particles.push(
            DVec2::new(x, -x),
            DVec2::new(2.0 * x, 0.5),
            1000.0 + x,
            x,
            0,
        );
    }
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.shuffle(&mut rand::rngs::StdRng::seed_from_u64(3));
    particles.permute(0..n, &order);
    for (k, &from) in order.iter().enumerate() {
        let x = from as f64;
        assert_eq!(particles.position[k], DVec2::new(x, -x));
        assert_eq!(particles.velocity[k], DVec2::new(2.0 * x, 0.5));
        assert_eq!(particles.density[k], 1000.0 + x);
        assert_eq!(particles.mass[k], x);
        assert_eq!(particles.id[k], from);
    }
}

#[test]
fn permuting_the_fluid_then_the_walls_moves_every_field_and_leaves_the_other_set() {
    // 30 000 fluid particles (the one-region gather of a long leading range) and 3 000 wall
    // particles (the per-field path); the integrator's reorder helper follows the same order.
    use rand::seq::SliceRandom;
    use ressac_core::particles::{Particles, FLUID_BODY};
    let (nf, nb) = (30_000usize, 3_000usize);
    let mut particles = Particles::<DVec2>::default();
    for i in 0..nf + nb {
        let x = i as f64;
        let body = if i < nf { FLUID_BODY } else { (i % 7) as u16 };
        particles.push(
            DVec2::new(x, -x),
            DVec2::new(2.0 * x, 0.5),
            1000.0 + x,
            x,
            body,
        );
        particles.acceleration[i] = DVec2::new(-x, 3.0 * x);
        particles.density_rate[i] = 0.25 * x;
    }
    let check = |p: &Particles<DVec2>, k: usize, from: usize| {
        let x = from as f64;
        assert_eq!(p.position[k], DVec2::new(x, -x), "slot {k}");
        assert_eq!(p.velocity[k], DVec2::new(2.0 * x, 0.5));
        assert_eq!(p.acceleration[k], DVec2::new(-x, 3.0 * x));
        assert_eq!(p.density[k], 1000.0 + x);
        assert_eq!(p.density_rate[k], 0.25 * x);
        assert_eq!(p.mass[k], x);
        assert_eq!(p.id[k], from as u32);
        let body = if from < nf {
            FLUID_BODY
        } else {
            (from % 7) as u16
        };
        assert_eq!(p.body[k], body);
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let mut fluid_order: Vec<u32> = (0..nf as u32).collect();
    fluid_order.shuffle(&mut rng);
    particles.permute(0..nf, &fluid_order);
    let mut history: Vec<f64> = (0..nf).flat_map(|i| [i as f64, -(i as f64)]).collect();
    let mut spare = Vec::new();
    ressac_core::integrator::reorder_strided(&mut history, 0, &fluid_order, 2, &mut spare);
    for (k, &from) in fluid_order.iter().enumerate() {
        check(&particles, k, from as usize);
        assert_eq!(history[2 * k], from as f64);
        assert_eq!(history[2 * k + 1], -(from as f64));
    }
    for k in nf..nf + nb {
        check(&particles, k, k);
    }
    let mut wall_order: Vec<u32> = (0..nb as u32).collect();
    wall_order.shuffle(&mut rng);
    particles.permute(nf..nf + nb, &wall_order);
    for (k, &from) in fluid_order.iter().enumerate() {
        check(&particles, k, from as usize);
    }
    for (k, &from) in wall_order.iter().enumerate() {
        check(&particles, nf + k, nf + from as usize);
    }
}

#[test]
fn moved_points_are_still_found_within_the_margin_of_the_last_sort() {
    // The cells are sorted once per step and queried during its stages: points that moved
    // since the sort by less than half the grid's margin (cells of 1.05 radii, as in a
    // scene) must all still be found.
    // On grids of 1 to 3 cells per radius, and through the rows of the cells the points were
    // sorted into too.
    for reach in 1..=3 {
        moved_points_are_found::<DVec2>(0.2, reach);
        moved_points_are_found::<DVec3>(0.1, reach);
    }
}

fn moved_points_are_found<V: ressac_core::Vector>(depth: f64, reach: usize) {
    use ressac_core::neighbours::{CandidateRows, CellGrid, ParticleSet};
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let radius = 0.02;
    let size = [0.3, 0.2, depth];
    let points: Vec<V> = (0..3000)
        .map(|_| V::from_fn(|a| rng.gen_range(0.0..size[a])))
        .collect();
    let pad = V::from_fn(|_| 2.0 * radius);
    let mut grid = CellGrid::with_reach(
        V::from_fn(|_| 0.0) - pad,
        V::from_fn(|a| size[a]) + pad,
        1.05 * radius / reach as f64,
        reach,
    );
    let (mut cells, mut order) = (Vec::new(), Vec::new());
    grid.sort_set(&points, ParticleSet::Fluid, 0, &mut cells, &mut order)
        .unwrap();
    // Sorted, then every point moves by up to 0.024 radii.
    let moved: Vec<V> = order
        .iter()
        .map(|&k| {
            let step = V::from_fn(|_| rng.gen_range(-1.0..1.0));
            let length = step.norm_squared().sqrt().max(1e-12);
            points[k as usize] + step * (0.024 * radius * rng.gen_range(0.0..1.0) / length)
        })
        .collect();
    let r2 = radius * radius;
    let mut pairs = 0usize;
    let mut sorted_rows = CandidateRows::default();
    let mut crossed = 0usize;
    for (a, p) in moved.iter().enumerate() {
        if grid.cell_of(*p) != grid.cell_of(points[order[a] as usize]) {
            crossed += 1;
        }
        let mut found = Vec::new();
        grid.for_each_neighbour(*p, &moved, r2, ParticleSet::Fluid, |b, _, _| found.push(b));
        let set = ParticleSet::Fluid;
        // Around the cell the point was sorted into instead of the cell it lies in now.
        let mut sorted = Vec::new();
        grid.for_each_neighbour_of_sorted(
            set,
            a,
            *p,
            &moved,
            r2,
            set,
            &mut sorted_rows,
            |b, _, _| sorted.push(b),
        );
        assert_eq!(
            sorted, found,
            "the rows of the sorted cell: the same neighbours in the same order"
        );
        found.sort_unstable();
        let brute: Vec<usize> = (0..moved.len())
            .filter(|&b| (moved[b] - *p).norm_squared() < r2)
            .collect();
        assert_eq!(
            found,
            brute,
            "{}D point {a} at {p:?}, reach {reach}",
            V::DIM
        );
        pairs += brute.len();
    }
    assert!(pairs > 2 * moved.len(), "test needs pairs ({pairs})");
    assert!(
        crossed > 20,
        "test needs points that left their cell ({crossed})"
    );
    // Queries out of index order (the cell of a sorted particle found by bisection).
    let mut backwards = CandidateRows::default();
    for a in (0..moved.len()).rev().step_by(7) {
        let (mut sorted, mut found) = (Vec::new(), Vec::new());
        let set = ParticleSet::Fluid;
        let p = moved[a];
        grid.for_each_neighbour(p, &moved, r2, set, |b, _, _| found.push(b));
        grid.for_each_neighbour_of_sorted(set, a, p, &moved, r2, set, &mut backwards, |b, _, _| {
            sorted.push(b)
        });
        assert_eq!(sorted, found, "point {a} queried backwards");
    }
}
