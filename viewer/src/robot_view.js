// Robots and ball as three.js objects, posed from the decoded world matrices each frame. Every body part
// is a box of a fixed per-part size (metres, in the part's own frame: x right, y forward, z up, as the Nao
// stands in rcssserver3d), coloured by team; a number label floats above each robot.
import * as THREE from 'three';

// Box sizes of the Nao's parts, keyed by mesh name without side prefix and type digit (rthigh -> thigh).
const PART_SIZES = {
  naobody: [0.1, 0.1, 0.18],
  naohead: [0.11, 0.11, 0.11],
  upperarm: [0.06, 0.08, 0.06],
  lowerarm: [0.05, 0.08, 0.05],
  thigh: [0.07, 0.07, 0.12],
  shank: [0.08, 0.07, 0.11],
  foot: [0.08, 0.16, 0.02],
};
const DEFAULT_SIZE = [0.05, 0.05, 0.05];
// The label is anchored just above the head and drawn above that point on screen (sprite centre below
// the label), so it never hides the robot's own body, even from the top view.
const LABEL_HEIGHT = 0.3; // m above the torso centre

export const TEAM_COLOURS = { left: 0x2f6fe0, right: 0xe03a3a, none: 0x9a9a9a };

function partKey(name) {
  if (name.startsWith('nao')) return name.replace(/\d+$/, '');
  return name.replace(/^[lr]/, '').replace(/\d+$/, '');
}

function labelTexture(text, colour) {
  const c = document.createElement('canvas');
  c.width = 128;
  c.height = 64;
  const g = c.getContext('2d');
  g.fillStyle = 'rgba(0,0,0,0.55)';
  g.fillRect(0, 0, 128, 64);
  g.fillStyle = '#' + colour.toString(16).padStart(6, '0');
  g.fillRect(0, 56, 128, 8);
  g.fillStyle = '#ffffff';
  g.font = 'bold 44px sans-serif';
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.fillText(text, 64, 30);
  const t = new THREE.CanvasTexture(c);
  t.colorSpace = THREE.SRGBColorSpace;
  return t;
}

export class RobotView {
  constructor(scene) {
    this.root = new THREE.Group();
    scene.add(this.root);
    this.geometries = new Map();
    this.materials = {
      left: new THREE.MeshLambertMaterial({ color: TEAM_COLOURS.left }),
      right: new THREE.MeshLambertMaterial({ color: TEAM_COLOURS.right }),
      none: new THREE.MeshLambertMaterial({ color: TEAM_COLOURS.none }),
    };
    this.labels = new Map(); // "left 7" -> texture, reused across full states
    this.robots = []; // per robot: {meshes: [...], label}
    this.structure = null; // the layout the meshes were made for
    this.ball = new THREE.Mesh(new THREE.SphereGeometry(1, 24, 16), new THREE.MeshLambertMaterial({ color: 0xffffff, emissive: 0x808080 }));
    this.ball.visible = false;
    scene.add(this.ball);
  }

  geometry(name) {
    const key = partKey(name);
    if (!this.geometries.has(key)) this.geometries.set(key, new THREE.BoxGeometry(...(PART_SIZES[key] || DEFAULT_SIZE)));
    return this.geometries.get(key);
  }

  label(side, unum) {
    const key = `${side} ${unum}`;
    if (!this.labels.has(key)) this.labels.set(key, labelTexture(String(unum), TEAM_COLOURS[side]));
    return this.labels.get(key);
  }

  // Makes meshes when the set of robots or their parts changed (a new full state), else reuses them.
  rebuild(state) {
    const layout = state.robots.map((r) => `${r.side}${r.unum}:${r.parts.map((p) => p.name).join(',')}`).join(';');
    if (layout === this.structure) return;
    this.structure = layout;
    for (const r of this.robots) {
      for (const m of r.meshes) this.root.remove(m);
      this.root.remove(r.label);
      r.label.material.dispose();
    }
    this.robots = state.robots.map((r) => {
      const meshes = r.parts.map((p) => {
        const m = new THREE.Mesh(this.geometry(p.name), this.materials[r.side]);
        m.matrixAutoUpdate = false;
        this.root.add(m);
        return m;
      });
      const label = new THREE.Sprite(new THREE.SpriteMaterial({ map: this.label(r.side, r.unum), depthTest: false, sizeAttenuation: false }));
      label.scale.set(0.036, 0.018, 1); // of the view's height: readable at any distance
      label.center.set(0.5, -0.1);
      label.renderOrder = 1;
      this.root.add(label);
      return { meshes, label };
    });
  }

  update(state) {
    this.rebuild(state);
    state.robots.forEach((r, i) => {
      const view = this.robots[i];
      r.parts.forEach((p, k) => {
        view.meshes[k].matrix.fromArray(p.matrix);
        view.meshes[k].matrixWorldNeedsUpdate = true;
      });
      view.label.position.set(r.position[0], r.position[1], r.position[2] + LABEL_HEIGHT);
    });
    if (state.ball) {
      this.ball.visible = true;
      this.ball.scale.setScalar(state.ballRadius);
      this.ball.position.set(...state.ball);
    } else {
      this.ball.visible = false;
    }
  }
}
