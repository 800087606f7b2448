// Colour maps for per-vertex fields: sRGB stops, evenly spaced from the field's minimum (first
// stop) to its maximum (last), interpolated linearly. Viridis and inferno are matplotlib's
// perceptually uniform maps, turbo is Google's rainbow replacement and cool-warm is Moreland's
// diverging map, each sampled at a handful of points (enough for a legend and a lookup texture).
export const colorMaps = {
  viridis: ['#440154', '#472c7a', '#3b518b', '#2c718e', '#21908d', '#27ad81', '#5cc863', '#aadc32', '#fde725'],
  inferno: ['#000004', '#1f0c48', '#550f6d', '#88226a', '#ba3655', '#e35933', '#f98c0a', '#f9c932', '#fcffa4'],
  turbo: ['#30123b', '#4145ab', '#4675ed', '#39a2fc', '#1bcfd4', '#24eca6', '#61fc6c', '#a4fc3b',
    '#d1e834', '#f3c63a', '#fe9b2d', '#f36315', '#d93806', '#b11901', '#7a0402'],
  coolwarm: ['#3b4cc0', '#6788ee', '#9abbff', '#c9d7f0', '#edd1c2', '#f7a889', '#e26952', '#b40426'],
};

export const colorMapNames = Object.keys(colorMaps);

function hexToRgb(hex) {
  const v = parseInt(hex.slice(1), 16);
  return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
}

/** The map sampled at n points as RGBA bytes (for a lookup texture). */
export function colorMapTable(name, n = 256) {
  const stops = colorMaps[name].map(hexToRgb);
  const out = new Uint8Array(4 * n);
  for (let i = 0; i < n; ++i) {
    const s = (i / (n - 1)) * (stops.length - 1);
    const k = Math.min(stops.length - 2, Math.floor(s));
    const f = s - k;
    for (let c = 0; c < 3; ++c) out[4 * i + c] = Math.round(stops[k][c] * (1 - f) + stops[k + 1][c] * f);
    out[4 * i + 3] = 255;
  }
  return out;
}

/** A CSS linear-gradient of the map, left (minimum) to right (maximum). */
export function colorMapGradient(name, direction = 'to right') {
  return `linear-gradient(${direction}, ${colorMaps[name].join(', ')})`;
}

// Region labels: Tableau 10 (the categorical palette of Tableau 10.0 and later, well known and
// made to be told apart), the n-th label in increasing order taking colour n modulo 10.
export const categoricalPalette = ['#4e79a7', '#f28e2b', '#e15759', '#76b7b2', '#59a14f', '#edc948', '#b07aa1',
  '#ff9da7', '#9c755f', '#bab0ac'];

/** The palette as RGBA bytes, one texel per colour (for a lookup texture read without filtering). */
export function categoricalTable() {
  const out = new Uint8Array(4 * categoricalPalette.length);
  categoricalPalette.forEach((hex, i) => {
    out.set([...hexToRgb(hex), 255], 4 * i);
  });
  return out;
}

/** The colour-map coordinate of the palette's colour for the label at `index` (0, 1, ...). */
export function categoricalCoordinate(index) {
  return ((index % categoricalPalette.length) + 0.5) / categoricalPalette.length;
}
