#!/usr/bin/env python3
"""Drafts the vfit garment catalogue: writes patterns/tshirt.json, patterns/dress.json
and patterns/skirt.json.

The patterns are drafted from the garment size chart below (finished garment measurements =
body measurements of the size + ease), one set of point coordinates per size, so every size is a
concrete pattern and the sizes overlay as a grading nest. Standard library only; run it again
after changing the chart:  python3 patterns/draft.py

Body measurements per size (cm), after JIS L 4005:2001 / EN 13402-3 nominal values for adult
women, size S M L XL: bust 80 88 96 104, waist 64 72 80 88, hips 88 96 104 112.

Coordinates: centimetres, each panel seen from outside the garment, x to the right, y up, hem
at y = 0. Outlines are counter-clockwise. See patterns/FORMAT.md.
"""
import json
import math
import os

SIZES = ["S", "M", "L", "XL"]
BODY = {  # body measurements, cm
    "bust": [80, 88, 96, 104],
    "waist": [64, 72, 80, 88],
    "hips": [88, 96, 104, 112],
}


def cubic(p0, p1, p2, p3, n=400):
    pts = []
    for i in range(n + 1):
        t = i / n
        a, b, c, d = (1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t * t * (1 - t), t ** 3
        pts.append((a * p0[0] + b * p1[0] + c * p2[0] + d * p3[0], a * p0[1] + b * p1[1] + c * p2[1] + d * p3[1]))
    return sum(math.dist(pts[i], pts[i + 1]) for i in range(n))


def bisect(f, lo, hi, it=80):
    for _ in range(it):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


class Panel:
    def __init__(self, name, placement):
        self.name = name
        self.placement = placement
        self.points = {}  # name -> {size: [x, y]}
        self.edges = []
        self.grain = {}

    def pt(self, name, size, xy):
        self.points.setdefault(name, {})[size] = [round(xy[0], 4), round(xy[1], 4)]

    def to_json(self):
        return {"name": self.name, "placement": self.placement, "grain": self.grain,
                "points": self.points, "edges": self.edges}


def pattern_doc(garment, description, fabric, edge_length_cm, chart, panels, seams):
    """The pattern file's JSON document (patterns/FORMAT.md)."""
    return {
        "format": "vfit-pattern", "version": 1, "garment": garment, "description": description,
        "units": "cm", "fabric": fabric, "sizes": SIZES, "default_size": "M",
        "mesh": {"edge_length_cm": edge_length_cm},
        "size_chart_cm": chart,
        "panels": [p.to_json() for p in panels],
        "seams": seams,
    }


def side_seams(pairs):
    """Left and right seams between each (panel_a.edge prefix, panel_b.edge prefix) pair."""
    return [{"a": f"{a}_{side}", "b": f"{b}_{side}", "reverse": True} for side in ("l", "r") for a, b in pairs]


def upper_edges(plus, minus, armhole_minus_controls):
    """The edges from the underarm over the shoulders and the neck to the other underarm, shared
    by the T-shirt's bodices and the dress's panels (the controls of the minus-side armhole are
    given in the order its points are named)."""
    return [
        {"name": f"armhole_{plus}", "from": f"underarm_{plus}",
         "path": [{"to": f"shoulder_{plus}", "controls": [f"ah_{plus}_1", f"ah_{plus}_2"]}]},
        {"name": f"shoulder_{plus}", "from": f"shoulder_{plus}", "path": [{"to": f"hps_{plus}"}]},
        {"name": "neck", "from": f"hps_{plus}", "path": [{"to": f"hps_{minus}", "controls": ["neck_1", "neck_2"]}]},
        {"name": f"shoulder_{minus}", "from": f"hps_{minus}", "path": [{"to": f"shoulder_{minus}"}]},
        {"name": f"armhole_{minus}", "from": f"shoulder_{minus}",
         "path": [{"to": f"underarm_{minus}", "controls": armhole_minus_controls}]},
    ]


def bodice(name, region, depth_neck, s, size, p, armhole):
    """Front or back torso panel of the T-shirt: p holds the size's dimensions."""
    a, L, sh, n, slope, d = p["half_chest"], p["length"], p["half_shoulder"], p["half_neck"], p["slope"], p["armhole_depth"]
    yu, ys = L - d, L - slope
    # Body side names: the front is seen from the front (+x = wearer's left), the back from
    # behind (+x = wearer's right).
    plus, minus = ("l", "r") if region == "torso_front" else ("r", "l")
    P = name
    pts = {
        f"hem_{minus}": (-p["half_hem"], 0), f"hem_{plus}": (p["half_hem"], 0),
        f"underarm_{plus}": (a, yu), f"shoulder_{plus}": (sh, ys), f"hps_{plus}": (n, L),
        f"hps_{minus}": (-n, L), f"shoulder_{minus}": (-sh, ys), f"underarm_{minus}": (-a, yu),
        # armhole controls (J shape: inward from the underarm, then up to the shoulder point)
        f"ah_{plus}_1": (a - armhole[0] * (a - sh), yu), f"ah_{plus}_2": (sh, yu + armhole[1] * (ys - yu)),
        f"ah_{minus}_1": (-sh, yu + armhole[1] * (ys - yu)), f"ah_{minus}_2": (-a + armhole[0] * (a - sh), yu),
        # neckline: a cubic from hps to hps whose lowest point is depth_neck below the hps
        "neck_1": (n * 0.55, L - depth_neck * 4 / 3), "neck_2": (-n * 0.55, L - depth_neck * 4 / 3),
    }
    for k, v in pts.items():
        s.pt(k, size, v)
    s.grain[size] = [[0, 0.2 * L], [0, 0.8 * L]]
    s.edges = [
        {"name": "hem", "from": f"hem_{minus}", "path": [{"to": f"hem_{plus}"}]},
        {"name": f"side_{plus}", "from": f"hem_{plus}", "path": [{"to": f"underarm_{plus}"}]},
        *upper_edges(plus, minus, [f"ah_{minus}_1", f"ah_{minus}_2"]),
        {"name": f"side_{minus}", "from": f"underarm_{minus}", "path": [{"to": f"hem_{minus}"}]},
    ]
    return math.dist((a, yu), (sh, ys)), cubic((a, yu), pts[f"ah_{plus}_1"], pts[f"ah_{plus}_2"], (sh, ys))


def tshirt():
    ease = 10.0  # cm over the body bust (relaxed knit)
    dims = []
    for i, size in enumerate(SIZES):
        chest = BODY["bust"][i] + ease
        dims.append({
            "half_chest": chest / 4, "half_hem": chest / 4 + 0.5, "length": 60 + 2 * i,
            "half_shoulder": 19 + 1.0 * i, "half_neck": 8 + 0.25 * i, "slope": 4.0,
            "armhole_depth": 21 + 1.0 * i, "sleeve_length": 10 + 1.0 * i,
            "half_bicep": (31 + 2 * i) / 2, "half_sleeve_hem": (28 + 2 * i) / 2,
        })
    front = Panel("front", {"region": "torso_front", "wrap": "cylinder_front"})
    back = Panel("back", {"region": "torso_back", "wrap": "cylinder_back"})
    sleeves = {"l": Panel("sleeve_l", {"region": "arm_left", "wrap": "cylinder_arm"}),
               "r": Panel("sleeve_r", {"region": "arm_right", "wrap": "cylinder_arm"})}
    armhole_shape = (0.8, 0.3)
    for i, size in enumerate(SIZES):
        p = dims[i]
        _, ah_len = bodice("front", "torso_front", 9.0, front, size, p, armhole_shape)
        bodice("back", "torso_back", 2.5, back, size, p, armhole_shape)
        b, h, SL = p["half_bicep"], p["half_sleeve_hem"], p["sleeve_length"]

        def cap_points(H, sgn):
            # sgn = -1: front on the left (-x) of the panel (left sleeve seen from the wearer's left)
            ua_f, top = (sgn * b, SL), (0.0, SL + H)
            c1, c2 = (sgn * 0.55 * b, SL + 0.1 * H), (sgn * 0.45 * b, SL + H)
            return ua_f, c1, c2, top

        H = bisect(lambda H: cubic(*reversed(cap_points(H, -1))) - ah_len, 0.5, 25.0)
        for side, sgn in (("l", -1), ("r", 1)):
            s = sleeves[side]
            ua_f, c1, c2, top = cap_points(H, sgn)
            s.pt("hem_f", size, (sgn * h, 0))
            s.pt("hem_b", size, (-sgn * h, 0))
            s.pt("underarm_f", size, ua_f)
            s.pt("underarm_b", size, (-ua_f[0], ua_f[1]))
            s.pt("top", size, top)
            s.pt("capf_1", size, c2)
            s.pt("capf_2", size, c1)
            s.pt("capb_1", size, (-c1[0], c1[1]))
            s.pt("capb_2", size, (-c2[0], c2[1]))
            s.grain[size] = [[0, 0.2 * SL], [0, SL]]
    for side, sgn in (("l", -1), ("r", 1)):
        s = sleeves[side]
        # Counter-clockwise: along the hem towards +x, up the +x underarm, over the cap, down.
        first, second = ("f", "b") if sgn < 0 else ("b", "f")
        cap = lambda k, frm, to, c: {"name": f"cap_{k}", "from": frm, "path": [{"to": to, "controls": c}]}
        edges = [{"name": "hem", "from": f"hem_{first}", "path": [{"to": f"hem_{second}"}]},
                 {"name": f"underarm_{second}", "from": f"hem_{second}", "path": [{"to": f"underarm_{second}"}]}]
        if second == "b":
            edges.append(cap("b", "underarm_b", "top", ["capb_1", "capb_2"]))
            edges.append(cap("f", "top", "underarm_f", ["capf_1", "capf_2"]))
        else:
            edges.append(cap("f", "underarm_f", "top", ["capf_2", "capf_1"]))
            edges.append(cap("b", "top", "underarm_b", ["capb_2", "capb_1"]))
        edges.append({"name": f"underarm_{first}", "from": f"underarm_{first}", "path": [{"to": f"hem_{first}"}]})
        s.edges = edges
    seams = []
    for side in ("l", "r"):
        seams += [
            {"a": f"front.shoulder_{side}", "b": f"back.shoulder_{side}", "reverse": True},
            {"a": f"front.side_{side}", "b": f"back.side_{side}", "reverse": True},
            {"a": f"front.armhole_{side}", "b": f"sleeve_{side}.cap_f", "reverse": True},
            {"a": f"back.armhole_{side}", "b": f"sleeve_{side}.cap_b", "reverse": True},
            {"a": f"sleeve_{side}.underarm_f", "b": f"sleeve_{side}.underarm_b", "reverse": True},
        ]
    chart = {s: {"body_bust": BODY["bust"][i], "chest": BODY["bust"][i] + ease,
                 "length": dims[i]["length"], "sleeve": dims[i]["sleeve_length"]} for i, s in enumerate(SIZES)}
    return pattern_doc("tshirt", "Crew-neck T-shirt with set-in short sleeves; knit, 10 cm ease at the chest.",
                       "cotton_jersey", 0.768, chart, [front, back, sleeves["l"], sleeves["r"]], seams)


def dress():
    ease = {"bust": 8.0, "waist": 10.0, "hips": 8.0}
    front = Panel("front", {"region": "torso_front", "wrap": "cylinder_front"})
    back = Panel("back", {"region": "torso_back", "wrap": "cylinder_back"})
    chart = {}
    for i, size in enumerate(SIZES):
        hb, hw, hh = [(BODY[k][i] + ease[k]) / 4 for k in ("bust", "waist", "hips")]
        L = 95 + 2 * i                       # HPS to hem (knee length)
        d = 20 + 1.0 * i                     # armhole depth
        y_waist, y_hip = L - 38 - 1.0 * i, L - 58 - 1.5 * i
        sh, n, slope = 17.0 + 0.75 * i, 7.5 + 0.25 * i, 4.0
        hem = hh + 5.0                       # slight A-line flare
        chart[size] = {"body_bust": BODY["bust"][i], "bust": 4 * hb, "waist": 4 * hw, "hips": 4 * hh, "length": L}
        for panel, depth, plus, minus in ((front, 10.0, "l", "r"), (back, 3.0, "r", "l")):
            for sgn, side in ((1, plus), (-1, minus)):
                panel.pt(f"hem_{side}", size, (sgn * hem, 0))
                panel.pt(f"hip_{side}", size, (sgn * hh, y_hip))
                panel.pt(f"waist_{side}", size, (sgn * hw, y_waist))
                panel.pt(f"underarm_{side}", size, (sgn * hb, L - d))
                panel.pt(f"shoulder_{side}", size, (sgn * sh, L - slope))
                panel.pt(f"hps_{side}", size, (sgn * n, L))
                # side seam curve controls between hip and waist, and waist and underarm
                panel.pt(f"hw_{side}_1", size, (sgn * hh, y_hip + 0.4 * (y_waist - y_hip)))
                panel.pt(f"hw_{side}_2", size, (sgn * hw, y_waist - 0.3 * (y_waist - y_hip)))
                panel.pt(f"wu_{side}_1", size, (sgn * hw, y_waist + 0.3 * (L - d - y_waist)))
                panel.pt(f"wu_{side}_2", size, (sgn * hb, L - d - 0.4 * (L - d - y_waist)))
                panel.pt(f"ah_{side}_1", size, (sgn * (hb - 0.6 * (hb - sh)), L - d))
                panel.pt(f"ah_{side}_2", size, (sgn * sh, L - d + 0.45 * (d - slope)))
            panel.pt("neck_1", size, (n * 0.55, L - depth * 4 / 3))
            panel.pt("neck_2", size, (-n * 0.55, L - depth * 4 / 3))
            panel.grain[size] = [[0, 0.2 * L], [0, 0.8 * L]]
    for panel, plus, minus in ((front, "l", "r"), (back, "r", "l")):
        panel.edges = [
            {"name": "hem", "from": f"hem_{minus}", "path": [{"to": f"hem_{plus}"}]},
            {"name": f"side_{plus}", "from": f"hem_{plus}", "path": [
                {"to": f"hip_{plus}"},
                {"to": f"waist_{plus}", "controls": [f"hw_{plus}_1", f"hw_{plus}_2"]},
                {"to": f"underarm_{plus}", "controls": [f"wu_{plus}_1", f"wu_{plus}_2"]}]},
            *upper_edges(plus, minus, [f"ah_{minus}_2", f"ah_{minus}_1"]),
            {"name": f"side_{minus}", "from": f"underarm_{minus}", "path": [
                {"to": f"waist_{minus}", "controls": [f"wu_{minus}_2", f"wu_{minus}_1"]},
                {"to": f"hip_{minus}", "controls": [f"hw_{minus}_2", f"hw_{minus}_1"]},
                {"to": f"hem_{minus}"}]},
        ]
    seams = side_seams([("front.shoulder", "back.shoulder"), ("front.side", "back.side")])
    return pattern_doc("dress", "Sleeveless knee-length A-line dress, front and back panels; woven, "
                                "8 cm ease at bust and hips, 10 cm at the waist.",
                       "woven_cotton_poly", 1.107, chart, [front, back], seams)


def skirt():
    """Knee-length A-line skirt: front and back panels gathered into a two-piece elastic waistband."""
    ease = {"waist": 2.0, "hips": 6.0}
    band_h = 4.0                              # waistband height, cm
    front = Panel("front", {"region": "torso_front", "wrap": "cylinder_front", "top": "waist",
                            "top_offset_cm": -band_h / 2})
    back = Panel("back", {"region": "torso_back", "wrap": "cylinder_back", "top": "waist",
                          "top_offset_cm": -band_h / 2})
    band_f = Panel("band_front", {"region": "torso_front", "wrap": "cylinder_front", "top": "waist",
                                  "top_offset_cm": band_h / 2})
    band_b = Panel("band_back", {"region": "torso_back", "wrap": "cylinder_back", "top": "waist",
                                 "top_offset_cm": band_h / 2})
    elastic = 0.85                            # relaxed waistband girth / the size's body waist
    chart = {}
    for i, size in enumerate(SIZES):
        hw, hh = [(BODY[k][i] + ease[k]) / 4 for k in ("waist", "hips")]
        hb = elastic * BODY["waist"][i] / 4   # the elastic band's half width; the skirt is gathered into it
        L = 54 + 1.5 * i                      # waistband seam to hem (knee length)
        y_hip = L - 19 - 0.5 * i              # hip line below the waistband
        hem = hh + 8.0                        # A-line flare
        chart[size] = {"body_waist": BODY["waist"][i], "body_hips": BODY["hips"][i], "waist": 4 * hb,
                       "skirt_waist": 4 * hw, "hips": 4 * hh, "length": L + band_h}
        for panel, plus, minus in ((front, "l", "r"), (back, "r", "l")):
            for sgn, side in ((1, plus), (-1, minus)):
                panel.pt(f"hem_{side}", size, (sgn * hem, 0))
                panel.pt(f"hip_{side}", size, (sgn * hh, y_hip))
                panel.pt(f"waist_{side}", size, (sgn * hw, L))
                panel.pt(f"hw_{side}_1", size, (sgn * hh, y_hip + 0.45 * (L - y_hip)))
                panel.pt(f"hw_{side}_2", size, (sgn * (hw + 0.25 * (hh - hw)), L - 0.2 * (L - y_hip)))
            panel.grain[size] = [[0, 0.2 * L], [0, 0.8 * L]]
        for panel, plus, minus in ((band_f, "l", "r"), (band_b, "r", "l")):
            for sgn, side in ((1, plus), (-1, minus)):
                panel.pt(f"bottom_{side}", size, (sgn * hb, 0))
                panel.pt(f"top_{side}", size, (sgn * hb, band_h))
            panel.grain[size] = [[0, 0], [0, band_h]]
    for panel, plus, minus in ((front, "l", "r"), (back, "r", "l")):
        panel.edges = [
            {"name": "hem", "from": f"hem_{minus}", "path": [{"to": f"hem_{plus}"}]},
            {"name": f"side_{plus}", "from": f"hem_{plus}", "path": [
                {"to": f"hip_{plus}"},
                {"to": f"waist_{plus}", "controls": [f"hw_{plus}_1", f"hw_{plus}_2"]}]},
            {"name": "waist", "from": f"waist_{plus}", "path": [{"to": f"waist_{minus}"}]},
            {"name": f"side_{minus}", "from": f"waist_{minus}", "path": [
                {"to": f"hip_{minus}", "controls": [f"hw_{minus}_2", f"hw_{minus}_1"]},
                {"to": f"hem_{minus}"}]},
        ]
    for panel, plus, minus in ((band_f, "l", "r"), (band_b, "r", "l")):
        panel.edges = [
            {"name": "seam", "from": f"bottom_{minus}", "path": [{"to": f"bottom_{plus}"}]},
            {"name": f"side_{plus}", "from": f"bottom_{plus}", "path": [{"to": f"top_{plus}"}]},
            {"name": "top", "from": f"top_{plus}", "path": [{"to": f"top_{minus}"}]},
            {"name": f"side_{minus}", "from": f"top_{minus}", "path": [{"to": f"bottom_{minus}"}]},
        ]
    seams = [{"a": "front.waist", "b": "band_front.seam", "reverse": True, "eased": True},
             {"a": "back.waist", "b": "band_back.seam", "reverse": True, "eased": True}]
    seams += side_seams([("front.side", "back.side"), ("band_front.side", "band_back.side")])
    return pattern_doc("skirt", "Knee-length A-line skirt gathered into a 4 cm elastic waistband (front and back "
                                "panels, two waistband pieces; the band's relaxed girth 85 % of the size's waist, so "
                                "that every size stays up on every body); cotton jersey, 6 cm ease at the hips.",
                       "cotton_jersey", 1.2, chart, [front, back, band_f, band_b], seams)


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    for name, doc in (("tshirt", tshirt()), ("dress", dress()), ("skirt", skirt())):
        with open(os.path.join(here, name + ".json"), "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
        print("wrote", os.path.join(here, name + ".json"))
