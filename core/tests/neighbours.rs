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
