import { defineConfig } from 'vite';

// The page is served by `servopneu serve` from web/dist; `npm run dev` proxies the API to
// a running serve on the default port.
export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, chunkSizeWarningLimit: 200 },
  server: { proxy: { '/api': 'http://127.0.0.1:8080', '/report': 'http://127.0.0.1:8080' } },
});
