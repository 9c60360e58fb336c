// The pitch as three.js objects: grass, white lines and the two goals, sized from the full state's soccer
// parameters (FieldLength, FieldWidth, GoalWidth, GoalHeight, GoalDepth; rcssserver3d's defaults
// otherwise). World axes as in the simulator: x along the field towards the right team's goal, z up.
import * as THREE from 'three';

const LINE = 0.05; // m, width of a painted line
const PENALTY_DEPTH = 1.8;
const PENALTY_WIDTH = 3.9;
const CENTRE_RADIUS = 2;
const POST_RADIUS = 0.05;

function strip(x1, y1, x2, y2, material) {
  const len = Math.hypot(x2 - x1, y2 - y1);
  const m = new THREE.Mesh(new THREE.PlaneGeometry(len + LINE, LINE), material);
  m.position.set((x1 + x2) / 2, (y1 + y2) / 2, 0.002);
  m.rotation.z = Math.atan2(y2 - y1, x2 - x1);
  return m;
}

function rod(from, to, radius, material) {
  const a = new THREE.Vector3(...from);
  const b = new THREE.Vector3(...to);
  const len = a.distanceTo(b);
  const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, len, 12), material);
  m.position.copy(a).add(b).multiplyScalar(0.5);
  // CylinderGeometry runs along +y; turn it onto a -> b.
  m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), b.clone().sub(a).normalize());
  return m;
}

function goal(sign, width, height, depth, postMaterial, netMaterial) {
  const g = new THREE.Group();
  const back = sign * depth;
  const w = width / 2;
  const parts = [
    rod([0, -w, 0], [0, -w, height], POST_RADIUS, postMaterial),
    rod([0, w, 0], [0, w, height], POST_RADIUS, postMaterial),
    rod([0, -w, height], [0, w, height], POST_RADIUS, postMaterial),
    rod([back, -w, height], [back, w, height], POST_RADIUS / 2, postMaterial),
    rod([0, -w, height], [back, -w, height], POST_RADIUS / 2, postMaterial),
    rod([0, w, height], [back, w, height], POST_RADIUS / 2, postMaterial),
  ];
  for (const p of parts) g.add(p);
  const net = new THREE.Mesh(new THREE.BoxGeometry(depth, width, height), netMaterial);
  net.position.set(back / 2, 0, height / 2);
  g.add(net);
  return g;
}

// params: {fieldLength, fieldWidth, goalWidth, goalHeight, goalDepth}
export function buildField(params) {
  const { fieldLength: L, fieldWidth: W, goalWidth, goalHeight, goalDepth } = params;
  const group = new THREE.Group();
  const surround = new THREE.Mesh(new THREE.PlaneGeometry(L + 8, W + 8), new THREE.MeshLambertMaterial({ color: 0x2f6b2f }));
  surround.position.z = -0.002;
  group.add(surround);
  const grass = new THREE.Mesh(new THREE.PlaneGeometry(L, W), new THREE.MeshLambertMaterial({ color: 0x3f8f3f }));
  group.add(grass);

  const white = new THREE.MeshBasicMaterial({ color: 0xffffff });
  const hl = L / 2;
  const hw = W / 2;
  const lines = [
    [-hl, -hw, hl, -hw], [-hl, hw, hl, hw], // touch lines
    [-hl, -hw, -hl, hw], [hl, -hw, hl, hw], // goal lines
    [0, -hw, 0, hw], // halfway line
  ];
  for (const side of [-1, 1]) {
    const xl = side * hl;
    const xi = side * (hl - PENALTY_DEPTH);
    const py = PENALTY_WIDTH / 2;
    lines.push([xi, -py, xi, py], [xl, -py, xi, -py], [xl, py, xi, py]);
  }
  for (const l of lines) group.add(strip(...l, white));
  const circle = new THREE.Mesh(new THREE.RingGeometry(CENTRE_RADIUS - LINE / 2, CENTRE_RADIUS + LINE / 2, 96), white);
  circle.position.z = 0.002;
  group.add(circle);
  const spot = new THREE.Mesh(new THREE.CircleGeometry(0.08, 24), white);
  spot.position.z = 0.002;
  group.add(spot);

  const post = new THREE.MeshLambertMaterial({ color: 0xf0f0f0 });
  const net = new THREE.MeshLambertMaterial({ color: 0xdddddd, transparent: true, opacity: 0.18, depthWrite: false });
  for (const side of [-1, 1]) {
    const g = goal(side, goalWidth, goalHeight, goalDepth, post, net);
    g.position.x = side * hl;
    group.add(g);
  }
  return group;
}
