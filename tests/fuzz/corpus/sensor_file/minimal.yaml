camera: {width: 64, height: 48, pixel_size: 7.0e-6}
lens: {magnification: 0.75}
mirror: {curvature: 48.22, center: [31.5, 23.5]}
laser: {baseline: 0.7569}
extraction: {rays: 64, r_min: 2}
