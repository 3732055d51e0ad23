// The page's controls over the 3D view: a title panel, and a bar with play/pause, the
// timeline (frame number and time, with the touch and door-open frames marked), speed, the
// animation list and the collision-box toggle. Plain DOM, no framework.

export const styleSheet = `
html, body { margin: 0; height: 100%; overflow: hidden; font: 14px/1.35 system-ui, sans-serif; color: #1d2430; }
#kine-canvas { display: block; position: fixed; inset: 0; }
.kv-panel { position: fixed; background: rgba(255,255,255,0.92); border: 1px solid #b9c2cf; border-radius: 6px;
  box-shadow: 0 1px 4px rgba(0,0,0,0.12); padding: 8px 12px; }
#kv-title { top: 10px; left: 10px; max-width: 46vw; }
#kv-title h1 { font-size: 16px; margin: 0 0 2px; }
#kv-title p { margin: 0; color: #4a5567; font-size: 13px; }
#kv-bar { left: 10px; right: 10px; bottom: 10px; display: flex; flex-wrap: wrap; align-items: center; gap: 8px 14px; }
#kv-bar button, #kv-bar select { font: inherit; padding: 3px 10px; border: 1px solid #8f9bad; border-radius: 4px; background: #f5f7fa; color: inherit; }
#kv-bar button { min-width: 74px; }
#kv-bar label { display: inline-flex; align-items: center; gap: 6px; }
#kv-bar label.kv-disabled { color: #8a93a0; }
#kv-timeline { flex: 1 1 300px; position: relative; min-width: 220px; padding-top: 14px; }
#kv-scrub { width: 100%; margin: 0; }
.kv-mark { position: absolute; top: 0; transform: translateX(-50%); font-size: 11px; white-space: nowrap; }
.kv-mark::after { content: ''; position: absolute; left: 50%; top: 13px; height: 12px; border-left: 2px solid currentColor; }
.kv-mark.touch { color: #c0392b; }
.kv-mark.open { color: #1e7a46; }
#kv-frame { font-variant-numeric: tabular-nums; min-width: 190px; }
#kv-curve { top: 10px; right: 10px; padding: 6px 8px 2px; }
#kine-error { position: fixed; top: 40%; left: 50%; transform: translate(-50%, -50%); background: #fff0f0; color: #8b1a1a;
  border: 1px solid #d08080; padding: 12px 16px; border-radius: 6px; max-width: 70vw; }
`;

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.appendChild(c);
  return e;
}

export function buildControls(parent, o) {
  const ui = { onPlay() {}, onScrub() {}, onSpeed() {}, onAnimation() {}, onCollision() {} };
  const title = el('div', { id: 'kv-title', class: 'kv-panel' }, el('h1', { text: o.title }));
  if (o.subtitle) title.appendChild(el('p', { text: o.subtitle }));
  parent.appendChild(title);

  const playButton = el('button', { id: 'kv-play', type: 'button', title: 'Play or pause (space)', text: 'Play' });
  const scrub = el('input', { id: 'kv-scrub', type: 'range', min: '0', max: '0', step: '1', value: '0', 'aria-label': 'frame' });
  const timeline = el('div', { id: 'kv-timeline' }, scrub);
  const frameLabel = el('span', { id: 'kv-frame', 'aria-live': 'off', text: 'frame 0 / 0' });
  const speed = el('select', { id: 'kv-speed', title: 'Playback speed' });
  for (const s of [0.25, 0.5, 1, 2]) speed.appendChild(el('option', { value: String(s), text: s + '\u00d7' }));
  speed.value = '1';
  const animations = el('select', { id: 'kv-animation', title: 'The file\'s animations' });
  o.animations.forEach((name, i) => animations.appendChild(el('option', { value: String(i), text: name })));
  if (o.animations.length < 2) animations.disabled = true;
  const collision = el('input', { id: 'kv-collision', type: 'checkbox' });
  collision.checked = o.collisionAvailable;
  collision.disabled = !o.collisionAvailable;
  const collisionLabel = el('label', { title: o.collisionTitle }, collision, document.createTextNode('collision boxes'));
  if (!o.collisionAvailable) collisionLabel.className = 'kv-disabled';
  collision.title = o.collisionTitle;

  const bar = el('div', { id: 'kv-bar', class: 'kv-panel' }, playButton, timeline, frameLabel,
    el('label', {}, document.createTextNode('speed'), speed),
    el('label', {}, document.createTextNode('animation'), animations), collisionLabel);
  parent.appendChild(bar);
  ui.curve = el('div', { id: 'kv-curve', class: 'kv-panel' });
  parent.appendChild(ui.curve);
  const error = el('div', { id: 'kine-error' });
  error.hidden = true;
  parent.appendChild(error);

  playButton.addEventListener('click', () => ui.onPlay());
  scrub.addEventListener('input', () => ui.onScrub(Number(scrub.value)));
  speed.addEventListener('change', () => ui.onSpeed(Number(speed.value)));
  animations.addEventListener('change', () => ui.onAnimation(Number(animations.value)));
  collision.addEventListener('change', () => ui.onCollision(collision.checked));
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); ui.onPlay(); }
  });

  let count = 1;
  ui.setRange = (frameCount, marks) => {
    count = frameCount;
    scrub.max = String(Math.max(0, frameCount - 1));
    for (const m of timeline.querySelectorAll('.kv-mark')) m.remove();
    for (const m of marks) {
      const fraction = frameCount > 1 ? m.frame / (frameCount - 1) : 0;
      const mark = el('div', { class: 'kv-mark ' + m.kind, title: m.label + ' at frame ' + m.frame, text: m.label + ' ' + m.frame });
      // The thumb's centre runs from half a thumb in from each end of the track.
      mark.style.left = `calc(${fraction * 100}% + ${(0.5 - fraction) * 16}px)`;
      timeline.appendChild(mark);
    }
  };
  ui.setFrame = (frame, frameCount, seconds) => {
    if (document.activeElement !== scrub || scrub.value !== String(frame)) scrub.value = String(frame);
    frameLabel.textContent = `frame ${frame} / ${Math.max(0, count - 1)} \u00b7 ${seconds.toFixed(2)} s`;
  };
  ui.setPlaying = (playing) => { playButton.textContent = playing ? 'Pause' : 'Play'; };
  ui.selectAnimation = (i) => { animations.value = String(i); };
  return ui;
}
