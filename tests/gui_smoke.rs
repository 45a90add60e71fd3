#[test]
fn t() {
    let mut h = egui_kittest::Harness::builder().with_size([200.0, 100.0]).wgpu().build_ui(|ui| {
        ui.label("x");
    });
    h.run();
    let img = h.render().unwrap();
    assert_eq!(img.width(), 200);
}
