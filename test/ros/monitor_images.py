#!/usr/bin/python3
"""Screenshots of an X display, and the checks scripts/check_monitors.sh makes on them.

  monitor_images.py rviz DISPLAY OUT.png
      Grabs DISPLAY (e.g. :5.0); passes when rviz's 3D view (the largest area of its
      background colour, 48 48 48) holds enough pixels of the robot model's colour (the
      URDF material 0.8 0.6 0.4, shaded by the light: r > g > b) near its centre. Without
      the robot model (no robot_description, no tf, a camera that lost it) there are none.
  monitor_images.py window DISPLAY OUT.png OUT2.png [SECONDS]
      Grabs DISPLAY twice, SECONDS (default 3) apart; passes when the belief monitor's
      window is drawn (a white figure with the velocity line's orange and z's blue in
      it) and the second grab differs from the first (the plots scroll: data arrive).
Exit 0 on pass; 1 with the reason on stderr. OUT files are written in either case (to
look at a failure), as palette PNGs (a few tens of kB, small enough to commit).
"""
import sys
import time

from PIL import Image, ImageChops, ImageGrab

RVIZ_BACKGROUND = (48, 48, 48)


def grab(display):
    try:
        return ImageGrab.grab(xdisplay=display).convert("RGB")
    except Exception as e:  # Pillow raises OSError or its own for a missing display
        sys.exit(f"cannot grab X display {display}: {e}")


def save(img, path):
    # 256 colours: the screenshots are flat UI colours and a few shades; the PNG shrinks
    # from ~300 kB to a fraction without a visible change.
    img.quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)


def robot_coloured(p):
    r, g, b = p
    return r > 70 and r - g > 15 and g - b > 15


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def view_box(img, colour):
    """The rectangle of rviz's 3D view: the columns and rows mostly of its background
    colour (stray pixels of that colour elsewhere, the colour swatch of the Displays
    panel, must not widen it). None when there is no such area."""
    w, h = img.size
    px = img.load()
    cols = [x for x in range(w) if sum(1 for y in range(0, h, 2) if px[x, y] == colour) > 0.15 * h]
    if not cols:
        return None
    x0, x1 = min(cols), max(cols) + 1
    rows = [y for y in range(h)
            if sum(1 for x in range(x0, x1, 2) if px[x, y] == colour) > 0.15 * (x1 - x0)]
    if not rows:
        return None
    return x0, min(rows), x1, max(rows) + 1


def check_rviz(display, out):
    img = grab(display)
    save(img, out)
    box = view_box(img, RVIZ_BACKGROUND)
    if box is None or (box[2] - box[0]) * (box[3] - box[1]) < 0.1 * img.size[0] * img.size[1]:
        fail(f"{out}: no rviz 3D view (an area of its background colour {RVIZ_BACKGROUND}, "
             f"found: {box}): rviz did not start or does not render")
    view = img.crop(box)
    w, h = view.size
    pts = [(i % w, i // w) for i, p in enumerate(view.getdata()) if robot_coloured(p)]
    # The cheetah seen from the side at 4.5 m covers about 4 % of the view; 0.3 % is a
    # margin for a pose folded up, far less than any toolbar icon could fake.
    need = int(0.003 * w * h)
    if len(pts) < need:
        fail(f"{out}: {len(pts)} robot-coloured pixels in rviz's 3D view {box} (need "
             f"{need}): the robot model is not shown")
    cx = sum(p[0] for p in pts) / len(pts) / w
    cy = sum(p[1] for p in pts) / len(pts) / h
    # The camera tracks base_link: the robot stays near the middle of the view. A camera
    # left at the origin would have lost a robot that ran off at 1-3 m/s.
    if not (0.25 < cx < 0.75 and 0.2 < cy < 0.8):
        fail(f"{out}: the robot model's pixels centre at ({cx:.2f}, {cy:.2f}) of the view, "
             "not near its middle: the camera does not follow base_link")
    print(f"rviz: {out}: view {box}, {len(pts)} robot pixels centred at ({cx:.2f}, {cy:.2f})")


def count(img, colour, tol=40):
    return sum(1 for p in img.getdata()
               if abs(p[0] - colour[0]) + abs(p[1] - colour[1]) + abs(p[2] - colour[2]) < tol)


def check_window(display, out, out2, seconds):
    first = grab(display)
    save(first, out)
    time.sleep(seconds)
    second = grab(display)
    save(second, out2)
    total = first.size[0] * first.size[1]
    white = count(first, (255, 255, 255), tol=3)
    if white < 0.3 * total:
        fail(f"{out}: {white} white pixels of {total}: no matplotlib figure on {display}")
    orange = count(first, (255, 127, 14))  # tab:orange, the forward velocity
    blue = count(first, (31, 119, 180))    # tab:blue, z (and q(y=0))
    if orange < 100 or blue < 100:
        fail(f"{out}: {orange} pixels of the velocity line's orange and {blue} of z's blue "
             "(need 100 each; a window without data has no blue and only the legend's 20-odd "
             "orange): the monitor shows no data")
    diff = ImageChops.difference(first, second).getbbox()
    if diff is None:
        fail(f"{out} and {out2}, {seconds} s apart, are identical: the monitor is not live")
    print(f"window: {out}: {orange} orange and {blue} blue pixels; changes within {diff} "
          f"after {seconds} s")


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "rviz":
        check_rviz(sys.argv[2], sys.argv[3])
    elif len(sys.argv) >= 5 and sys.argv[1] == "window":
        check_window(sys.argv[2], sys.argv[3], sys.argv[4],
                     float(sys.argv[5]) if len(sys.argv) > 5 else 3.0)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
