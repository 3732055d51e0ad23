// The kine view page: plays the model that `kine view` inlined into index.html (a GLB or BVH
// text as base64, with a JSON config beside it). Bundled with three.js into one classic script
// (no modules, no fetches), so the page works from file:// as well as from a server.
// Test hook: window.kineView (see the end of start()).
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { styleSheet, buildControls } from './controls.js';
import { curveSvg } from './curve.js';

// kine's exports name these: the body boxes' node and the door scene's objects.
// GLTFLoader sanitises node names ("wall left" becomes "wall_left") and keeps the file's in userData.
const kCollisionNames = ['body', 'body boxes', 'wall left', 'wall right', 'lintel', 'door', 'knob'];
const kWallNames = ['wall left', 'wall right', 'lintel'];
const fileName = (o) => (o.userData && o.userData.name) || o.name;
const kBackground = 0xdfe5ec;

function decodeBase64(text) {
  const binary = atob(text.replace(/\s+/g, ''));
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

function loadGlb(bytes) {
  return new Promise((resolve, reject) => {
    new GLTFLoader().parse(bytes.buffer, '', (gltf) => resolve({ root: gltf.scene, clips: gltf.animations }), reject);
  });
}

// BVH: three.js adds position channels to OFFSET (kine writes the root at OFFSET 0 0 0 with
// absolute positions, so that agrees). Scaled to metres; joints drawn as lines and dots.
function loadBvh(text, metresPerUnit) {
  const result = new BVHLoader().parse(text);
  // three.js binds a track to a bone through its name, and ':', '.', '/', '[', ']' and spaces
  // mean something there: Mixamo's "mixamorig:Hips" bound to nothing and played a still
  // T-pose. Every bone gets three.js's sanitised name (unique), and its tracks follow.
  const renamed = new Map();
  const used = new Set();
  for (const bone of result.skeleton.bones) {
    const base = THREE.PropertyBinding.sanitizeNodeName(bone.name) || 'joint';
    let name = base;
    for (let k = 2; used.has(name); k++) name = base + '_' + k;
    used.add(name);
    if (!renamed.has(bone.name)) renamed.set(bone.name, name);
    bone.name = name;
  }
  for (const track of result.clip.tracks) {
    const m = /^(.*)\.(position|quaternion|scale)$/.exec(track.name);  // BVHLoader's "bone.position"
    if (m && renamed.has(m[1])) track.name = renamed.get(m[1]) + '.' + m[2];
  }
  const root = new THREE.Group();
  root.name = 'bvh';
  const rig = new THREE.Group();
  rig.scale.setScalar(metresPerUnit > 0 ? metresPerUnit : 1);
  rig.add(result.skeleton.bones[0]);
  // A Z-up file (Blender's exporter writes an armature built in Blender so) stands along Z at
  // rest: turned upright, -90 degrees about X.
  const lo = new THREE.Vector3(Infinity, Infinity, Infinity), hi = new THREE.Vector3(-Infinity, -Infinity, -Infinity);
  rig.updateMatrixWorld(true);
  const p = new THREE.Vector3();
  for (const bone of result.skeleton.bones) {
    bone.getWorldPosition(p);
    lo.min(p);
    hi.max(p);
  }
  const zUp = hi.z - lo.z > 1.5 * (hi.y - lo.y);
  if (zUp) rig.rotation.x = -Math.PI / 2;
  root.add(rig);
  const helper = new THREE.SkeletonHelper(result.skeleton.bones[0]);
  helper.material.linewidth = 2;
  helper.material.color = new THREE.Color(0x203a68);
  root.add(helper);
  const dot = new THREE.SphereGeometry(0.025, 12, 8);
  const dotMaterial = new THREE.MeshStandardMaterial({ color: 0xc0504d, roughness: 0.6 });
  for (const bone of result.skeleton.bones) {
    const m = new THREE.Mesh(dot, dotMaterial);
    m.scale.setScalar(1 / rig.scale.x);
    bone.add(m);
  }
  result.clip.name = result.clip.name && result.clip.name !== 'animation' ? result.clip.name : 'BVH motion';
  return { root, clips: [result.clip], bones: result.skeleton.bones, helperRoot: rig, zUp };
}

// Frames per second of a clip from its keys: the smallest gap between two keys of any track.
function framesPerSecond(clip) {
  let gap = Infinity;
  for (const track of clip.tracks) {
    for (let i = 1; i < track.times.length; i++) {
      const d = track.times[i] - track.times[i - 1];
      if (d > 1e-6 && d < gap) gap = d;
    }
  }
  return Number.isFinite(gap) ? Math.max(1, Math.round(1 / gap)) : 30;
}

function fail(message) {
  console.error('kine view: ' + message);
  const box = document.getElementById('kine-error');
  if (box) {
    box.textContent = 'Cannot show this file: ' + message;
    box.hidden = false;
  }
  if (window.kineView) window.kineView.error = message;
}

async function start() {
  const config = JSON.parse(document.getElementById('kine-config').textContent);
  document.title = 'kine view: ' + config.title;
  const style = document.createElement('style');
  style.textContent = styleSheet;
  document.head.appendChild(style);

  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  renderer.domElement.id = 'kine-canvas';
  document.body.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(kBackground);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 2.0));
  const sun = new THREE.DirectionalLight(0xffffff, 2.2);
  sun.position.set(3, 6, 4);
  scene.add(sun);

  const bytes = decodeBase64(document.getElementById('kine-model').textContent);
  const model = config.kind === 'bvh' ? loadBvh(new TextDecoder().decode(bytes), config.metres_per_unit)
                                      : await loadGlb(bytes);
  // A glTF in another unit than metres (a converter's centimetres): drawn in metres.
  if (config.kind !== 'bvh' && config.metres_per_unit && config.metres_per_unit !== 1) model.root.scale.multiplyScalar(config.metres_per_unit);
  scene.add(model.root);
  // A character's own lights (KHR_lights_punctual) come with it; keep ours as well.

  const collision = [];
  model.root.traverse((o) => { if (kCollisionNames.includes(fileName(o))) collision.push(o); });
  // The wall is seen through, so that the character stays in sight on both sides of it.
  const walls = collision.filter((o) => kWallNames.includes(fileName(o)));
  for (const w of walls) {
    w.traverse((m) => {
      if (!m.isMesh) return;
      m.material = m.material.clone();
      m.material.transparent = true;
      m.material.opacity = 0.45;
      m.material.depthWrite = false;
    });
  }
  const hasDoorScene = walls.length > 0;
  let skeletonHelper = null;
  model.root.traverse((o) => {
    if (!skeletonHelper && o.isSkinnedMesh && collision.includes(o)) {
      skeletonHelper = new THREE.SkeletonHelper(o.skeleton.bones[0].parent || o.skeleton.bones[0]);
      skeletonHelper.setColors(new THREE.Color(0x203a68), new THREE.Color(0x203a68));
      skeletonHelper.visible = false;
      scene.add(skeletonHelper);
    }
  });

  const mixer = new THREE.AnimationMixer(model.root);
  const clips = model.clips;
  let action = null, clip = null, fps = config.fps || 30, frameCount = 1;
  let time = 0, playing = false, speed = 1;

  function apply(t) {
    if (!action) return;
    action.paused = false;
    action.enabled = true;
    action.time = t;
    mixer.update(0);
  }
  function frameOf(t) { return Math.min(frameCount - 1, Math.max(0, Math.floor(t * fps + 1e-4))); }
  function duration() { return clip ? clip.duration : 0; }

  // Bounds of everything over the whole clip (skinned vertices where there is a skin; joints for a BVH).
  function animatedBounds() {
    const box = new THREE.Box3();
    const samples = Math.max(2, Math.min(60, frameCount));
    for (let i = 0; i < samples; i++) {
      apply(duration() * i / (samples - 1));
      model.root.updateMatrixWorld(true);
      model.root.traverse((o) => { if (o.isSkinnedMesh) o.skeleton.update(); });
      if (model.bones) {
        const p = new THREE.Vector3();
        for (const b of model.bones) box.expandByPoint(b.getWorldPosition(p));
      } else {
        // Framed on what moves and what it meets (not the whole wall).
        model.root.traverse((o) => {
          if (o.isMesh && !walls.includes(o)) box.expandByObject(o, true);
        });
      }
    }
    if (box.isEmpty()) box.setFromCenterAndSize(new THREE.Vector3(0, 0.9, 0), new THREE.Vector3(1, 1.8, 1));
    return box;
  }
  function characterBounds() {
    // The moving part only (not the walls): for the test's screen region.
    const box = new THREE.Box3();
    model.root.updateMatrixWorld(true);
    if (model.bones) {
      const p = new THREE.Vector3();
      for (const b of model.bones) box.expandByPoint(b.getWorldPosition(p));
      box.expandByScalar(0.05);
    } else {
      model.root.traverse((o) => {
        if (o.isSkinnedMesh) { o.skeleton.update(); box.expandByObject(o, true); }
      });
      if (box.isEmpty()) box.expandByObject(model.root, true);
    }
    return box;
  }

  const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.01, 1000);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  let grid = null;

  function frameCamera() {
    const box = animatedBounds();
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const radius = Math.max(0.2, size.length() / 2);
    // Front three-quarter view from slightly above: kine's characters face +Z.
    // With kine's door scene: from behind the character, on the knob's side, above the lintel's
    // height, so the reach, the swing and the walk through all show.
    const direction = hasDoorScene ? new THREE.Vector3(-0.8, 0.55, -1).normalize() : new THREE.Vector3(0.55, 0.35, 1).normalize();
    const vfov = THREE.MathUtils.degToRad(camera.fov);
    const hfov = 2 * Math.atan(Math.tan(vfov / 2) * camera.aspect);
    const distance = radius / Math.sin(Math.min(vfov, hfov) / 2) * 1.1;
    camera.position.copy(center).addScaledVector(direction, distance);
    camera.near = distance / 100;
    camera.far = distance * 100;
    // The picture centred in the space above the control bar.
    const bar = document.getElementById('kv-bar');
    const lift = bar ? bar.offsetHeight / 2 : 0;
    camera.setViewOffset(window.innerWidth, window.innerHeight, 0, lift, window.innerWidth, window.innerHeight);
    camera.updateProjectionMatrix();
    controls.target.copy(center);
    controls.update();
    if (grid) scene.remove(grid);
    const extent = Math.max(size.x, size.z, 2) * 2.5;
    const cell = extent > 20 ? 1 : 0.25;
    const divisions = Math.max(4, Math.round(extent / cell));
    grid = new THREE.GridHelper(divisions * cell, divisions, 0x7a8494, 0xb4bcc8);
    grid.position.set(center.x, Math.min(0, box.min.y), center.z);
    scene.add(grid);
  }

  const ui = buildControls(document.body, {
    title: config.title,
    subtitle: config.summary || '',
    animations: clips.map((c, i) => c.name || 'animation ' + (i + 1)),
    collisionAvailable: collision.length > 0,
    collisionTitle: collision.length > 0
      ? 'Show or hide the collision boxes (the body boxes and the door scene)'
      : config.kind === 'bvh'
        ? 'Disabled: this BVH has no kine collision boxes (a BVH holds only the skeleton and its motion)'
        : 'Disabled: this file has no kine collision boxes (a "body" node or the door scene\'s "wall left", "wall right", "lintel", "door", "knob")',
  });
  if (config.curve) ui.curve.appendChild(curveSvg(config.curve));
  else ui.curve.remove();

  function showFrame() {
    const f = frameOf(time);
    ui.setFrame(f, frameCount, time);
  }
  function selectClip(index) {
    if (action) action.stop();
    clip = clips[index] || null;
    if (!clip) { frameCount = 1; ui.setRange(1, []); showFrame(); return; }
    action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    if (!config.fps) fps = framesPerSecond(clip);
    frameCount = Math.max(1, Math.round(clip.duration * fps) + 1);
    const marks = [];
    if (config.touch_frame >= 0 && config.touch_frame < frameCount) marks.push({ frame: config.touch_frame, label: 'touch', kind: 'touch' });
    if (config.door_open_frame >= 0 && config.door_open_frame < frameCount) marks.push({ frame: config.door_open_frame, label: 'door open', kind: 'open' });
    ui.setRange(frameCount, marks);
    time = 0;
    apply(time);
    frameCamera();
    apply(time);
    showFrame();
  }

  function setFrame(n) {
    const f = Math.min(frameCount - 1, Math.max(0, Math.round(Number(n) || 0)));
    time = Math.min(duration(), f / fps);
    apply(time);
    showFrame();
    renderer.render(scene, camera);
    return f;
  }
  function play() { playing = true; ui.setPlaying(true); }
  function pause() { playing = false; ui.setPlaying(false); }

  ui.onPlay = () => (playing ? pause() : play());
  ui.onScrub = (f) => { pause(); setFrame(f); };
  ui.onSpeed = (s) => { speed = s; };
  ui.onAnimation = (i) => { selectClip(i); };
  ui.onCollision = (shown) => {
    for (const o of collision) o.visible = shown;
    if (skeletonHelper) skeletonHelper.visible = !shown;
  };

  window.addEventListener('resize', () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    const bar = document.getElementById('kv-bar');
    camera.setViewOffset(window.innerWidth, window.innerHeight, 0, bar ? bar.offsetHeight / 2 : 0, window.innerWidth, window.innerHeight);
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
  });

  // The animation asked for by name, else the last: the one kine retarget or export just added.
  let first = clips.length > 0 ? clips.length - 1 : 0;
  if (config.animation) {
    const k = clips.findIndex((c) => c.name === config.animation);
    if (k >= 0) first = k;
  }
  if (clips.length > 0) ui.selectAnimation(first);
  selectClip(first);
  const clock = new THREE.Clock();
  renderer.setAnimationLoop(() => {
    const dt = Math.min(clock.getDelta(), 0.1);
    if (playing && clip) {
      time += dt * speed;
      if (time > clip.duration) time = clip.duration > 0 ? time % clip.duration : 0;
      apply(time);
      showFrame();
    }
    controls.update();
    renderer.render(scene, camera);
  });

  window.kineView = {
    ready: true,
    error: null,
    get frame() { return frameOf(time); },
    get frameCount() { return frameCount; },
    get fps() { return fps; },
    get playing() { return playing; },
    get animation() { return clip ? clip.name : null; },
    zUp: !!model.zUp,
    touchFrame: config.touch_frame,
    doorOpenFrame: config.door_open_frame,
    animations: clips.map((c) => c.name),
    collisionBoxes: collision.length,
    texturedMaterials: countTextured(model.root),
    setFrame, play, pause,
    selectAnimation(i) { ui.selectAnimation(i); selectClip(i); },
    // The character's box on screen, in CSS pixels: {x, y, width, height}.
    characterRect() { return screenRect(characterBounds(), camera, renderer.domElement); },
  };
  play();
}

function countTextured(root) {
  let n = 0;
  root.traverse((o) => {
    if (!o.isMesh) return;
    for (const m of Array.isArray(o.material) ? o.material : [o.material]) if (m && m.map) n++;
  });
  return n;
}

function screenRect(box, camera, canvas) {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  const p = new THREE.Vector3();
  for (let i = 0; i < 8; i++) {
    p.set(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z).project(camera);
    const x = (p.x + 1) / 2 * canvas.clientWidth, y = (1 - p.y) / 2 * canvas.clientHeight;
    x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
  }
  const clamp = (v, hi) => Math.max(0, Math.min(hi, v));
  x0 = clamp(x0, canvas.clientWidth); x1 = clamp(x1, canvas.clientWidth);
  y0 = clamp(y0, canvas.clientHeight); y1 = clamp(y1, canvas.clientHeight);
  return { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
}

window.addEventListener('error', (e) => fail(e.message || String(e)));
window.addEventListener('DOMContentLoaded', () => {
  start().catch((e) => fail(e && e.message ? e.message : String(e)));
});
