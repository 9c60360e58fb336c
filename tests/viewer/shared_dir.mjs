// Where the viewer tests find the shared reference folder: $KICKLAB_SHARED_DIR, else ../shared next to
// the repository (as tests/support/shared_dir.hpp). Returns null when the file is absent, so a test can skip.
import { existsSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');

export function sharedFile(relative) {
  const dir = process.env.KICKLAB_SHARED_DIR || join(repo, '..', 'shared');
  const path = join(dir, relative);
  return existsSync(path) ? path : null;
}

export const viewerSrc = join(repo, 'viewer', 'src');
