// Playback at the scene's frame rate: which key (frame index) is on show,
// advanced from the wall clock while playing so that one second of playback
// is one second of simulated time (times `speed`), whatever the display's
// refresh rate; past the last frame it loops. Frames are never interpolated:
// the view shows whole frames, skipping some when drawing is slow.

export class Player {
  // onFrame(index) is called whenever the frame on show changes.
  constructor(onFrame) {
    this.onFrame = onFrame;
    this.count = 1;
    this.frameRate = 30;
    this.index = 0;
    this.speed = 1;
    this.playing = false;
    this.onPlayingChange = () => {};
  }

  reset(count, frameRate) {
    this.pause();
    this.count = Math.max(1, count);
    this.frameRate = frameRate > 0 ? frameRate : 30;
    this.seek(0);
  }

  seek(index) {
    this.index = Math.max(0, Math.min(this.count - 1, Math.round(index)));
    if (this.playing) this.restartClock();
    this.onFrame(this.index);
  }

  step(delta) {
    this.pause();
    this.seek(this.index + delta);
  }

  play() {
    if (this.playing || this.count < 2) return;
    // Playing from the last frame starts over.
    if (this.index === this.count - 1) this.seek(0);
    this.playing = true;
    this.restartClock();
    this.onPlayingChange(true);
    this.tick();
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    cancelAnimationFrame(this.request);
    this.onPlayingChange(false);
  }

  toggle() {
    if (this.playing) this.pause();
    else this.play();
  }

  restartClock() {
    this.clockStart = performance.now();
    this.clockIndex = this.index;
  }

  tick() {
    this.request = requestAnimationFrame(() => {
      if (!this.playing) return;
      const elapsed = (performance.now() - this.clockStart) / 1000;
      let next = this.clockIndex + Math.floor(elapsed * this.frameRate * this.speed);
      // Past the last frame, play loops from the first.
      if (next >= this.count) {
        next %= this.count;
        this.restartClock();
        this.clockIndex = next;
      }
      if (next !== this.index) {
        this.index = next;
        this.onFrame(this.index);
      }
      this.tick();
    });
  }
}
