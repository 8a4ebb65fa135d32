//! Tests of `render::heatmap` (pictures of 2D scalar arrays (voxel-field slices and projections)
//! and maximum-intensity projections of 3D voxel fields).

use deep_trails::render::colormap::Colormap;

use deep_trails::render::heatmap::*;

/// Volume of zeros with one hot voxel at `(x, y, z)`.
fn one_hot(dims: [usize; 3], x: usize, y: usize, z: usize) -> Vec<f32> {
    let mut v = vec![0.0; dims[0] * dims[1] * dims[2]];
    v[x + dims[0] * (y + dims[1] * z)] = 5.0;
    v
}

fn argmax(img: &[f32], w: usize) -> (usize, usize) {
    let (i, _) = img
        .iter()
        .enumerate()
        .fold((0, f32::NEG_INFINITY), |(bi, bv), (i, &v)| {
            if v > bv { (i, v) } else { (bi, bv) }
        });
    (i % w, i / w)
}

#[test]
fn mip_puts_a_hot_voxel_at_the_documented_pixel_for_each_axis() {
    let dims = [7, 5, 4];
    let (x, y, z) = (2, 3, 1);
    let vol = one_hot(dims, x, y, z);
    let cases = [
        (0, (5, 4), (y, 4 - 1 - z)),
        (1, (7, 4), (x, 4 - 1 - z)),
        (2, (7, 5), (x, 5 - 1 - y)),
    ];
    for (axis, (ew, eh), pixel) in cases {
        let (img, w, h) = max_intensity_projection(&vol, dims, axis).unwrap();
        assert_eq!((w, h), (ew, eh), "axis {axis}");
        assert_eq!(argmax(&img, w), pixel, "axis {axis}");
        assert_eq!(img[pixel.0 + w * pixel.1], 5.0);
        assert_eq!(img.iter().filter(|&&v| v == 5.0).count(), 1);
    }
}

#[test]
fn mip_takes_the_maximum_along_each_ray_and_skips_nan() {
    // 2 x 1 x 3 volume: along Z the column at x=0 holds 1, NaN, 3 -> 3; at x=1 all NaN.
    let vol = [1.0, f32::NAN, f32::NAN, f32::NAN, 3.0, f32::NAN];
    let (img, w, h) = max_intensity_projection(&vol, [2, 1, 3], 2).unwrap();
    assert_eq!((w, h), (2, 1));
    assert_eq!(img[0], 3.0);
    assert!(img[1].is_nan());
}

#[test]
fn mip_rejects_bad_shapes() {
    assert!(matches!(
        max_intensity_projection(&[0.0; 5], [2, 2, 2], 0),
        Err(HeatmapError::Shape {
            len: 5,
            expected: 8,
            ..
        })
    ));
    assert!(matches!(
        max_intensity_projection(&[], [0, 2, 2], 0),
        Err(HeatmapError::Empty { .. })
    ));
    assert!(matches!(
        max_intensity_projection(&[0.0; 8], [2, 2, 2], 3),
        Err(HeatmapError::Axis(3))
    ));
    assert!(Heatmap::new(&[0.0; 3], 2, 2).is_err());
}

#[test]
fn heatmap_maps_min_and_max_to_colormap_ends() {
    // 2 x 1 image, values 0 and 10, 4 screen px per data px, no title: the image starts at
    // (12, 12).
    let hm = Heatmap::new(&[0.0, 10.0], 2, 1)
        .unwrap()
        .colormap(Colormap::Inferno)
        .pixel_size(4);
    let c = hm.render();
    assert_eq!(c.pixel(13, 13), Colormap::Inferno.rgb(0.0));
    assert_eq!(c.pixel(17, 13), Colormap::Inferno.rgb(1.0));
}

#[test]
fn log_scale_places_decades_evenly_and_nan_is_grey() {
    let hm = Heatmap::new(&[1.0, 10.0, 100.0, f32::NAN, -1.0], 5, 1)
        .unwrap()
        .scale(Scale::Log)
        .pixel_size(2);
    assert_eq!(hm.value_range(), (1.0, 100.0));
    assert!((hm.normalise(10.0, 1.0, 100.0) - 0.5).abs() < 1e-6);
    assert_eq!(hm.normalise(-1.0, 1.0, 100.0), 0.0);
    let c = hm.render();
    assert_eq!(c.pixel(12 + 3 * 2, 12), NAN_COLOUR);
    assert_eq!(c.pixel(12 + 2, 12), Colormap::Viridis.rgb(0.5));
}
