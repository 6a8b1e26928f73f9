use glam::Vec3;
use hairmesh::strands::*;
fn main() {
    for m in ["long", "bob", "ponytail", "volume"] {
        let mut p = hairmesh::preset::builtin_preset("straight").unwrap();
        p.strands.count = 4000;
        p.hair_mesh = m.into();
        let mesh = p.load_hair_mesh().unwrap();
        let inputs = GeneratorInputs::new(&mesh, &p);
        let v = generate(&inputs);
        let mut bad = std::collections::BTreeMap::new();
        for (i, x) in v.iter().enumerate() {
            let d = hairmesh::head::outside_distance(Vec3::from(x.position));
            if d < 0.0 {
                let e = bad.entry((x.w * 32.0) as u32).or_insert((0, 0.0f32));
                e.0 += 1;
                e.1 = e.1.min(d);
                let _ = i;
            }
        }
        println!("{m}: {:?}", bad);
    }
}
