/* The CLI's SVG writer (svg_plot.h): themes, frames, ticks, grids, axes, curves, bands, dots, text. */
#include "svg_plot.h"

#include <math.h>
#include <string.h>

static const svg_theme LIGHT = {
    "light",
    "#ffffff",
    "#222222",
    "#666666",
    "#e4e4e4",
    "#555555",
    {"#d62728", "#2ca02c", "#1f77b4", "#7f7f7f", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22"},
};

static const svg_theme DARK = {
    "dark",
    "#1b1d23",
    "#e8e8e8",
    "#a0a4ad",
    "#30343c",
    "#8a8f99",
    {"#ff6b6b", "#69db7c", "#4dabf7", "#c0c0c0", "#b197fc", "#ffa94d", "#e0a47a", "#f783ac", "#3bc9db", "#d8e15a"},
};

const svg_theme* svg_theme_light(void) { return &LIGHT; }
const svg_theme* svg_theme_dark(void) { return &DARK; }

void svg_escape(FILE* out, const char* text, size_t length) {
    for (size_t i = 0; i < length; i++) {
        const unsigned char c = (unsigned char)text[i];
        switch (c) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        default: fputc(c < 0x20 && c != '\t' ? '?' : (c == 0x7f ? '?' : (int)c), out); break;
        }
    }
}

void svg_begin(svg_canvas* canvas, FILE* out, const svg_theme* theme, double width, double height, const char* title) {
    canvas->out = out;
    canvas->theme = theme;
    canvas->width = width;
    canvas->height = height;
    fprintf(out,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">\n"
            "<title>",
            width, height, width, height);
    svg_escape(out, title, strlen(title));
    fprintf(out, "</title>\n<rect width=\"100%%\" height=\"100%%\" fill=\"%s\"/>\n", theme->background);
}

void svg_end(const svg_canvas* canvas) { fputs("</svg>\n", canvas->out); }

void svg_text(const svg_canvas* canvas, double x, double y, const svg_font* font, const char* text) {
    const svg_font none = {0, NULL, NULL, 0, 0};
    if (!font) font = &none;
    fprintf(canvas->out, "<text x=\"%.1f\" y=\"%.1f\" font-family=\"sans-serif\" font-size=\"%g\" fill=\"%s\"", x, y,
            font->size > 0 ? font->size : 12.0, font->color ? font->color : canvas->theme->text);
    if (font->anchor && strcmp(font->anchor, "start") != 0) fprintf(canvas->out, " text-anchor=\"%s\"", font->anchor);
    if (font->bold) fputs(" font-weight=\"bold\"", canvas->out);
    if (font->rotate != 0.0) fprintf(canvas->out, " transform=\"rotate(%g %.1f %.1f)\"", font->rotate, x, y);
    fputc('>', canvas->out);
    svg_escape(canvas->out, text, strlen(text));
    fputs("</text>\n", canvas->out);
}

static void svg_stroke_attributes(const svg_canvas* canvas, const svg_stroke* stroke) {
    const svg_stroke none = {NULL, 0, NULL, 0, 0};
    if (!stroke) stroke = &none;
    fprintf(canvas->out, " fill=\"none\" stroke=\"%s\" stroke-width=\"%g\"",
            stroke->color ? stroke->color : canvas->theme->text, stroke->width > 0 ? stroke->width : 1.5);
    if (stroke->dash) fprintf(canvas->out, " stroke-dasharray=\"%s\"", stroke->dash);
    if (stroke->opacity > 0 && stroke->opacity < 1) fprintf(canvas->out, " stroke-opacity=\"%g\"", stroke->opacity);
    if (stroke->round) fputs(" stroke-linecap=\"round\" stroke-linejoin=\"round\"", canvas->out);
}

void svg_line(const svg_canvas* canvas, double x1, double y1, double x2, double y2, const svg_stroke* stroke) {
    fprintf(canvas->out, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"", x1, y1, x2, y2);
    svg_stroke_attributes(canvas, stroke);
    fputs("/>\n", canvas->out);
}

double svg_frame_x(const svg_frame* f, double x) { return f->left + (x - f->x0) / (f->x1 - f->x0) * f->width; }
double svg_frame_y(const svg_frame* f, double y) { return f->top + (f->y1 - y) / (f->y1 - f->y0) * f->height; }

void svg_frame_fit_area(svg_frame* f) {
    const double scale = fmin(f->width / (f->x1 - f->x0), f->height / (f->y1 - f->y0));
    const double width = (f->x1 - f->x0) * scale, height = (f->y1 - f->y0) * scale;
    f->left += 0.5 * (f->width - width);
    f->top += 0.5 * (f->height - height);
    f->width = width;
    f->height = height;
}

double svg_nice_step(double range, int max_ticks) {
    if (!(range > 0.0) || !isfinite(range)) return 1.0;
    const double rough = range / (max_ticks > 0 ? max_ticks : 5);
    const double power = pow(10.0, floor(log10(rough)));
    const double fraction = rough / power;
    return (fraction <= 1.0 ? 1.0 : fraction <= 2.0 ? 2.0 : fraction <= 5.0 ? 5.0 : 10.0) * power;
}

void svg_nice_window(double* lo, double* hi, int max_ticks, double* step) {
    if (!isfinite(*lo) || !isfinite(*hi)) *lo = *hi = 0.0;
    const double magnitude = fmax(fabs(*lo), fabs(*hi));
    /* a constant, or float noise around one (1 +- 1e-7): a window around it, so noise stays flat */
    if (*hi - *lo <= 1e-5 * magnitude || *hi - *lo <= 1e-12) {
        const double middle = 0.5 * (*lo + *hi), pad = magnitude > 0.0 ? 0.1 * magnitude : 1.0;
        *lo = middle - pad;
        *hi = middle + pad;
    }
    *step = svg_nice_step(*hi - *lo, max_ticks);
    *lo = floor(*lo / *step + 1e-9) * *step;
    *hi = ceil(*hi / *step - 1e-9) * *step;
}

/* Ticks k * step within [lo, hi] (with a little slack for rounding). */
static double svg_first_tick(double lo, double step) { return ceil(lo / step - 1e-9) * step; }

void svg_grid(const svg_canvas* canvas, const svg_frame* f, double x_step, double y_step) {
    const svg_stroke grid = {canvas->theme->grid, 1.0, NULL, 0, 0};
    fputs("<g>\n", canvas->out);
    if (x_step > 0)
        for (double x = svg_first_tick(f->x0, x_step); x <= f->x1 + 1e-9 * x_step; x += x_step)
            svg_line(canvas, svg_frame_x(f, x), f->top, svg_frame_x(f, x), f->top + f->height, &grid);
    if (y_step > 0)
        for (double y = svg_first_tick(f->y0, y_step); y <= f->y1 + 1e-9 * y_step; y += y_step)
            svg_line(canvas, f->left, svg_frame_y(f, y), f->left + f->width, svg_frame_y(f, y), &grid);
    fprintf(canvas->out, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"%s\"/>\n",
            f->left, f->top, f->width, f->height, canvas->theme->axis);
    fputs("</g>\n", canvas->out);
}

/* A tick value with as many decimals as the step needs (%g for very small or large values); -0 and
 * rounding noise (1e-17) print as 0. */
static void svg_tick_label(double value, double step, char* out, size_t size) {
    if (fabs(value) < 1e-9 * step) value = 0.0;
    if (step >= 1e-4 && fabs(value) < 1e7) {
        const int decimals = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
        snprintf(out, size, "%.*f", decimals, value);
    } else {
        snprintf(out, size, "%.4g", value);
    }
}

void svg_axes(const svg_canvas* canvas, const svg_frame* f, double x_step, double y_step, const char* x_title,
              const char* y_title) {
    char label[32];
    const svg_font ticks_x = {11, "middle", canvas->theme->muted, 0, 0};
    const svg_font ticks_y = {11, "end", canvas->theme->muted, 0, 0};
    if (x_step > 0)
        for (double x = svg_first_tick(f->x0, x_step); x <= f->x1 + 1e-9 * x_step; x += x_step) {
            svg_tick_label(x, x_step, label, sizeof label);
            svg_text(canvas, svg_frame_x(f, x), f->top + f->height + 15, &ticks_x, label);
        }
    if (y_step > 0)
        for (double y = svg_first_tick(f->y0, y_step); y <= f->y1 + 1e-9 * y_step; y += y_step) {
            svg_tick_label(y, y_step, label, sizeof label);
            svg_text(canvas, f->left - 6, svg_frame_y(f, y) + 4, &ticks_y, label);
        }
    if (x_title) {
        const svg_font title = {12, "middle", canvas->theme->text, 0, 0};
        svg_text(canvas, f->left + 0.5 * f->width, f->top + f->height + 32, &title, x_title);
    }
    if (y_title) {
        const double x = f->left - 46, y = f->top + 0.5 * f->height;
        const svg_font title = {12, "middle", canvas->theme->text, 0, -90};
        svg_text(canvas, x, y, &title, y_title);
    }
}

void svg_polyline(const svg_canvas* canvas, const svg_frame* frame, const double* xs, const double* ys, size_t count,
                  const svg_stroke* stroke) {
    size_t i = 0;
    while (i < count) {
        while (i < count && !(isfinite(xs[i]) && isfinite(ys[i]))) i++;
        if (i >= count) break;
        fputs("<polyline", canvas->out);
        svg_stroke_attributes(canvas, stroke);
        fputs(" points=\"", canvas->out);
        for (int first = 1; i < count && isfinite(xs[i]) && isfinite(ys[i]); i++, first = 0)
            fprintf(canvas->out, "%s%.2f,%.2f", first ? "" : " ", svg_frame_x(frame, xs[i]), svg_frame_y(frame, ys[i]));
        fputs("\"/>\n", canvas->out);
    }
}

void svg_path(const svg_canvas* canvas, const svg_frame* frame, const double* xs, const double* ys, size_t count,
              const svg_stroke* stroke) {
    int first = 1;
    fputs("<path", canvas->out);
    svg_stroke_attributes(canvas, stroke);
    fputs(" d=\"", canvas->out);
    for (size_t i = 0; i < count; i++) {
        if (!(isfinite(xs[i]) && isfinite(ys[i]))) {
            first = 1;
            continue;
        }
        fprintf(canvas->out, "%s%.2f,%.2f", first ? (i ? " M" : "M") : " L", svg_frame_x(frame, xs[i]),
                svg_frame_y(frame, ys[i]));
        first = 0;
    }
    fputs("\"/>\n", canvas->out);
}

void svg_band(const svg_canvas* canvas, const svg_frame* frame, const double* xs, const double* lo, const double* hi,
              size_t count, const char* color, double opacity) {
    if (count == 0) return;
    fprintf(canvas->out, "<polygon fill=\"%s\" fill-opacity=\"%g\" stroke=\"none\" points=\"", color, opacity);
    for (size_t i = 0; i < count; i++)
        fprintf(canvas->out, "%s%.2f,%.2f", i ? " " : "", svg_frame_x(frame, xs[i]), svg_frame_y(frame, hi[i]));
    for (size_t i = count; i-- > 0;)
        fprintf(canvas->out, " %.2f,%.2f", svg_frame_x(frame, xs[i]), svg_frame_y(frame, lo[i]));
    fputs("\"/>\n", canvas->out);
}

void svg_dots(const svg_canvas* canvas, const svg_frame* frame, const double* xs, const double* ys, size_t count,
              const char* color, double radius, const char* outline) {
    if (count == 0) return;
    fprintf(canvas->out, "<g fill=\"%s\"", color);
    if (outline) fprintf(canvas->out, " stroke=\"%s\" stroke-width=\"1\"", outline);
    fputc('>', canvas->out);
    for (size_t i = 0; i < count; i++)
        if (isfinite(xs[i]) && isfinite(ys[i]))
            fprintf(canvas->out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%g\"/>", svg_frame_x(frame, xs[i]),
                    svg_frame_y(frame, ys[i]), radius);
    fputs("</g>\n", canvas->out);
}

double svg_legend_entry(const svg_canvas* canvas, double x, double y, const svg_stroke* stroke, const char* label,
                        const char* detail) {
    svg_stroke sample = *stroke;
    if (sample.width < 3) sample.width = 3;
    svg_line(canvas, x, y - 4, x + 22, y - 4, &sample);
    svg_text(canvas, x + 30, y, NULL, label);
    if (!detail) return 18;
    const svg_font muted = {12, NULL, canvas->theme->muted, 0, 0};
    svg_text(canvas, x + 30, y + 15, &muted, detail);
    return 38;
}
