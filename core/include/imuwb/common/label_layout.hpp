#pragma once
// Text labels next to points on a plot, placed so that they never overlap one another and stay
// inside the plot area (issue 11: the Allan plot's term labels ran into each other). One home for
// the rule, used by the workstation's Allan plot and the report painter alike. Plain C++ (no Qt).
//
// Greedy, in the order given: each label tries positions around its anchor (right-above, right-
// below, left-above, left-below, then further out above and below in steps of its height) and
// takes the first that lies inside the area and overlaps no label placed before it; when none
// does, the one with the least overlap. Device coordinates, y down.
#include <algorithm>
#include <cmath>
#include <vector>

namespace imuwb::labels {

struct Box {
    double x = 0, y = 0, w = 0, h = 0;  // top-left corner and size
    double right() const { return x + w; }
    double bottom() const { return y + h; }
};

inline double overlap_area(const Box& a, const Box& b) {
    const double w = std::min(a.right(), b.right()) - std::max(a.x, b.x);
    const double h = std::min(a.bottom(), b.bottom()) - std::max(a.y, b.y);
    return w > 0 && h > 0 ? w * h : 0.0;
}

inline bool inside(const Box& b, const Box& area) {
    return b.x >= area.x && b.y >= area.y && b.right() <= area.right() &&
           b.bottom() <= area.bottom();
}

struct Wanted {
    double ax = 0, ay = 0;  // anchor (the point the label names)
    double w = 0, h = 0;    // text size
};

// One box per wanted label, in the same order. `gap`: distance from the anchor.
inline std::vector<Box> place(const std::vector<Wanted>& wanted, const Box& area,
                              double gap = 4.0) {
    std::vector<Box> placed;
    placed.reserve(wanted.size());
    for (const auto& l : wanted) {
        std::vector<Box> candidates = {
            {l.ax + gap, l.ay - gap - l.h, l.w, l.h},        // right, above
            {l.ax + gap, l.ay + gap, l.w, l.h},              // right, below
            {l.ax - gap - l.w, l.ay - gap - l.h, l.w, l.h},  // left, above
            {l.ax - gap - l.w, l.ay + gap, l.w, l.h},        // left, below
        };
        for (int k = 1; k <= 6; ++k)
            for (const double side : {l.ax + gap, l.ax - gap - l.w}) {
                candidates.push_back({side, l.ay - gap - l.h * (1 + k), l.w, l.h});
                candidates.push_back({side, l.ay + gap + l.h * k, l.w, l.h});
            }
        Box best = candidates.front();
        double best_cost = 1e300;
        for (auto c : candidates) {
            // Pulled inside the area when it sticks out (a label at the edge).
            c.x = std::clamp(c.x, area.x, std::max(area.x, area.right() - c.w));
            c.y = std::clamp(c.y, area.y, std::max(area.y, area.bottom() - c.h));
            double cost = 0;
            for (const auto& p : placed)
                cost += overlap_area(c, p);
            if (!inside(c, area)) cost += c.w * c.h;
            if (cost < best_cost) {
                best_cost = cost;
                best = c;
                if (cost == 0) break;
            }
        }
        placed.push_back(best);
    }
    return placed;
}

}  // namespace imuwb::labels
