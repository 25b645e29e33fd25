#![allow(dead_code, unused_imports)]
use antipodal::geometry::PlanarObject;

pub use antipodal::geometry::examples::{
    ellipse, paper_example1 as example1_points, random_star as star,
};

pub fn example1() -> PlanarObject {
    PlanarObject::closed(example1_points()).unwrap()
}
