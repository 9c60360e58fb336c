// RoboViz debug drawings as three.js objects in world coordinates (RoboViz's frame is the field frame: x
// towards the right goal, z up, as the scene here), one group per set, and the panel (#draw-sets) with a
// checkbox per set. A set's group is rebuilt only when its shown buffer changed (a swap); toggling a set
// only hides its group. Lines and circles of a set are one LineSegments, its points one Points per size
// (WebGL draws lines one pixel wide whatever the thickness).
import * as THREE from 'three';

const CIRCLE_SEGMENTS = 48;
const CIRCLE_Z = 0.01; // m: just above the grass and its painted lines

function rgba(c) {
  const [r = 1, g = 1, b = 1, a = 1] = c || [];
  return { colour: new THREE.Color(r, g, b), alpha: a };
}

function annotationSprite(text, colour) {
  const c = document.createElement('canvas');
  const g = c.getContext('2d');
  g.font = 'bold 28px sans-serif';
  c.width = Math.ceil(g.measureText(text).width) + 12;
  c.height = 36;
  g.font = 'bold 28px sans-serif';
  g.fillStyle = `#${colour.getHexString()}`;
  g.textBaseline = 'middle';
  g.fillText(text, 6, 18);
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false, transparent: true }));
  s.renderOrder = 10;
  const h = 0.3; // m, the text's height in the world
  s.scale.set((h * c.width) / c.height, h, 1);
  s.center.set(0, 0);
  return s;
}

function buildSet(shapes) {
  const group = new THREE.Group();
  const lineVerts = [];
  const lineColours = [];
  const pointsBySize = new Map();
  const seg = (a, b, colour) => {
    lineVerts.push(...a, ...b);
    lineColours.push(colour.r, colour.g, colour.b, colour.r, colour.g, colour.b);
  };
  for (const s of shapes) {
    const { colour, alpha } = rgba(s.color);
    switch (s.op) {
      case 'line':
        seg(s.a, s.b, colour);
        break;
      case 'circle':
        for (let i = 0; i < CIRCLE_SEGMENTS; i += 1) {
          const t0 = (2 * Math.PI * i) / CIRCLE_SEGMENTS;
          const t1 = (2 * Math.PI * (i + 1)) / CIRCLE_SEGMENTS;
          seg([s.x + s.radius * Math.cos(t0), s.y + s.radius * Math.sin(t0), CIRCLE_Z],
            [s.x + s.radius * Math.cos(t1), s.y + s.radius * Math.sin(t1), CIRCLE_Z], colour);
        }
        break;
      case 'point': {
        const size = s.size > 0 ? s.size : 4;
        if (!pointsBySize.has(size)) pointsBySize.set(size, { v: [], c: [] });
        const p = pointsBySize.get(size);
        p.v.push(...s.p);
        p.c.push(colour.r, colour.g, colour.b);
        break;
      }
      case 'sphere': {
        const m = new THREE.Mesh(new THREE.SphereGeometry(s.radius, 16, 12),
          new THREE.MeshBasicMaterial({ color: colour, transparent: alpha < 1, opacity: alpha }));
        m.position.set(...s.p);
        group.add(m);
        break;
      }
      case 'polygon': {
        // A fan from the first corner (RoboViz's polygons are convex).
        const v = [];
        for (let i = 1; i + 1 < s.points.length; i += 1) v.push(...s.points[0], ...s.points[i], ...s.points[i + 1]);
        const geo = new THREE.BufferGeometry();
        geo.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
        group.add(new THREE.Mesh(geo, new THREE.MeshBasicMaterial({ color: colour, side: THREE.DoubleSide, transparent: alpha < 1, opacity: alpha })));
        break;
      }
      case 'annotation': {
        const sprite = annotationSprite(s.text, colour);
        sprite.position.set(...s.p);
        group.add(sprite);
        break;
      }
      default:
        break;
    }
  }
  if (lineVerts.length) {
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(lineVerts, 3));
    geo.setAttribute('color', new THREE.Float32BufferAttribute(lineColours, 3));
    group.add(new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ vertexColors: true })));
  }
  for (const [size, p] of pointsBySize) {
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(p.v, 3));
    geo.setAttribute('color', new THREE.Float32BufferAttribute(p.c, 3));
    group.add(new THREE.Points(geo, new THREE.PointsMaterial({ size, sizeAttenuation: false, vertexColors: true })));
  }
  return group;
}

function dispose(group) {
  group.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material) {
      if (o.material.map) o.material.map.dispose();
      o.material.dispose();
    }
  });
}

export class DrawView {
  // sets: a DrawSets; panel: the #draw-sets element (hidden while there is no set).
  constructor(scene, sets, panel) {
    this.root = new THREE.Group();
    this.root.name = 'drawings';
    scene.add(this.root);
    this.sets = sets;
    this.panel = panel;
    this.list = panel.querySelector('ul') || panel.appendChild(document.createElement('ul'));
    this.groups = new Map(); // name -> {group, version}
    this.shownVersion = -1;
    this.listed = '';
  }

  // Brings the scene and the panel up to date with the sets; cheap when nothing changed.
  update() {
    if (this.sets.version === this.shownVersion) return;
    this.shownVersion = this.sets.version;
    const names = this.sets.names();
    for (const [name, g] of this.groups) {
      if (names.includes(name)) continue;
      this.root.remove(g.group);
      dispose(g.group);
      this.groups.delete(name);
    }
    for (const name of names) {
      const s = this.sets.sets.get(name);
      let g = this.groups.get(name);
      if (!g || g.version !== s.version) {
        if (g) {
          this.root.remove(g.group);
          dispose(g.group);
        }
        g = { group: buildSet(s.front), version: s.version };
        g.group.name = name;
        this.groups.set(name, g);
        this.root.add(g.group);
      }
      g.group.visible = s.enabled;
    }
    this.updatePanel(names);
  }

  updatePanel(names) {
    this.panel.hidden = names.length === 0;
    const key = names.join('\n');
    if (key !== this.listed) {
      this.listed = key;
      this.list.replaceChildren(...names.map((name) => {
        const li = document.createElement('li');
        const label = document.createElement('label');
        const box = document.createElement('input');
        box.type = 'checkbox';
        box.dataset.set = name;
        box.addEventListener('change', () => this.sets.setEnabled(name, box.checked));
        label.append(box, ` ${name}`);
        li.append(label);
        return li;
      }));
    }
    for (const box of this.list.querySelectorAll('input')) box.checked = this.sets.isEnabled(box.dataset.set);
  }
}
