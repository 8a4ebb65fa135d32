//! Every scene shipped in `scenes/` validates (parses, builds its schedules).

#[test]
fn every_shipped_scene_validates() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut n = 0;
    let mut stack = vec![dir];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "ron") {
                let o = std::process::Command::new(env!("CARGO_BIN_EXE_deep-trails"))
                    .args(["validate", p.to_str().unwrap()])
                    .output()
                    .unwrap();
                assert!(
                    o.status.success(),
                    "{}: {}",
                    p.display(),
                    String::from_utf8_lossy(&o.stderr)
                );
                n += 1;
            }
        }
    }
    assert!(n >= 4, "expected the shipped scenes, found {n}");
}
