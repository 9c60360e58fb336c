// Camera control: free orbit (OrbitControls), follow the ball, follow a player, top view. Following
// moves the orbit target onto the followed thing and drags the camera along by the same amount, so the
// user can still orbit and zoom around it.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export class CameraModes {
  constructor(camera, canvas, fieldLength) {
    this.camera = camera;
    this.controls = new OrbitControls(camera, canvas);
    this.controls.enableDamping = false;
    this.controls.maxPolarAngle = Math.PI / 2 - 0.02; // stay above the grass
    this.fieldLength = fieldLength;
    this.mode = 'orbit';
    this.player = null; // {side, unum} followed in 'player' mode
    this.home();
  }

  home() {
    this.camera.position.set(0, -this.fieldLength * 0.62, this.fieldLength * 0.45);
    this.controls.target.set(0, 0, 0);
    this.controls.update();
  }

  set(mode, player = null) {
    this.mode = mode;
    if (player) this.player = player;
    if (mode === 'top') {
      // Straight down over the centre; a hair of y offset keeps OrbitControls away from its pole.
      this.controls.target.set(0, 0, 0);
      this.camera.position.set(0, -0.01, this.fieldLength * 0.95);
      this.controls.update();
    } else if (mode === 'orbit') {
      this.home();
    } else {
      this.closeUp = true; // the next update puts the camera a few metres behind the followed thing
    }
  }

  // Called every frame with the decoded state.
  update(state) {
    let focus = null;
    if (this.mode === 'ball' && state.ball) focus = state.ball;
    if (this.mode === 'player' && this.player) {
      const r = state.robots.find((x) => x.side === this.player.side && x.unum === this.player.unum);
      if (r) focus = r.position;
    }
    if (focus) {
      const target = new THREE.Vector3(focus[0], focus[1], Math.min(focus[2], 0.4));
      const delta = target.clone().sub(this.controls.target);
      this.controls.target.copy(target);
      if (this.closeUp) this.camera.position.copy(target).add(new THREE.Vector3(0, -2.6, 1.6));
      else this.camera.position.add(delta);
      this.closeUp = false;
    }
    this.controls.update();
  }
}
