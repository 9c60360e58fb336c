// The clock text of the HUD: game seconds as mm:ss, rounded down (rcssserver3d sends times like 6.35999).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { formatClock } from '../../viewer/src/hud.js';

test('game time is shown as mm:ss, rounded down', () => {
  assert.equal(formatClock(0), '00:00');
  assert.equal(formatClock(6.35999), '00:06');
  assert.equal(formatClock(59.99), '00:59');
  assert.equal(formatClock(60), '01:00');
  assert.equal(formatClock(299.999999999), '05:00'); // float noise just under a whole second
  assert.equal(formatClock(600.02), '10:00');
  assert.equal(formatClock(-1), '00:00');
});
