fn main() {
    for dip in [73.0, 61.0 + 50.0/60.0, 45.0, 0.0, -90.0, 90.0, -45.0] {
        let p = drillcal::profile::Profile::new(dip, &Default::default()).unwrap();
        println!("dip {dip:.4} max {:?} counts {} {} times {:.0} {:.0}", p.dilution_pct_max, p.times.dual_count, p.times.common_count, p.times.dual_s, p.times.common_s);
        for q in &p.parameters { println!("  {:5} ai {:5} inv {} P {} G {:8.4} H {:8.4} C {:8.4} X {:8.4} tie {} dil {:.4}", q.name, q.alpha_i_deg, q.roll_invariant, q.period_deg, q.alpha_m_g_deg, q.alpha_m_h_deg, q.alpha_m_common_deg, q.alpha_m_crossover_deg, q.tie, q.dilution_pct); }
    }
}
