//! The cell-linked list and the kiddo k-d tree find exactly the brute-force pairs.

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
