fn main() {
    for d in (-90..=90).step_by(5) {
        let p = drillcal::profile::Profile::new(d as f64, &Default::default()).unwrap();
        print!("{d}:{} ", p.times.common_count);
    }
    println!();
}
