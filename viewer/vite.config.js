// Builds the viewer into $KICKLAB_VIEWER_OUT (the build step passes <build>/viewer), default viewer/dist.
// base './' keeps asset URLs relative, so the page works from whatever path the server mounts it at.
import { resolve } from 'node:path';
import { defineConfig } from 'vite';

const outDir = resolve(process.env.KICKLAB_VIEWER_OUT || resolve(__dirname, 'dist'));

export default defineConfig({
  root: __dirname,
  base: './',
  logLevel: 'warn',
  build: {
    outDir,
    emptyOutDir: true,
    chunkSizeWarningLimit: 1024,
    sourcemap: false,
  },
});
