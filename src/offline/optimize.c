/* ga_optimize: rewrites the animation data of an asset (optimize_reduce.c does the reduction) and
 * keeps everything else. The output JSON is the input text with only these values replaced:
 * "animations" (optimized ones; others copied), "accessors" and "bufferViews" (entries other content
 * uses are copied at their indices, only byteOffset patched when their buffer was compacted; entries
 * only optimized animations used are reused for the new data or become placeholders), "buffers"
 * (lengths and URIs), and "extensionsUsed" / "extensionsRequired" (EXT_meshopt_compression added).
 * The result is loaded back, checked for new validation errors and measured against the input. */
#include "io/json.h"
#include "offline/optimize.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#if GA_WITH_MESHOPT
#    include <meshoptimizer.h>
#endif

/* ---- a growable byte string ---------------------------------------------------------------------- */

typedef struct ga__sb {
    char* data;
    size_t size, capacity;
    bool failed;
    const ga_allocator* allocator;
} ga__sb;

static void ga__sb_reserve(ga__sb* sb, size_t more) {
    if (sb->failed) return;
    if (sb->size + more + 1 <= sb->capacity) return;
    size_t cap = sb->capacity ? sb->capacity : 256;
    while (cap < sb->size + more + 1) {
        if (cap > SIZE_MAX / 2) {
            sb->failed = true;
            return;
        }
        cap *= 2;
    }
    char* next = (char*)ga__alloc(sb->allocator, cap);
    if (!next) {
        sb->failed = true;
        return;
    }
    if (sb->size) memcpy(next, sb->data, sb->size);
    ga__free(sb->allocator, sb->data);
    sb->data = next;
    sb->capacity = cap;
}
static void ga__sb_put(ga__sb* sb, const void* data, size_t n) {
    if (n == 0) return;
    ga__sb_reserve(sb, n);
    if (sb->failed) return;
    memcpy(sb->data + sb->size, data, n);
    sb->size += n;
    sb->data[sb->size] = 0;
}
static void ga__sb_str(ga__sb* sb, const char* s) { ga__sb_put(sb, s, strlen(s)); }
static void ga__sb_fmt(ga__sb* sb, const char* format, ...) __attribute__((format(printf, 2, 3)));
static void ga__sb_fmt(ga__sb* sb, const char* format, ...) {
    char small[256];
    va_list ap;
    va_start(ap, format);
    int n = vsnprintf(small, sizeof small, format, ap);
    va_end(ap);
    if (n < 0) {
        sb->failed = true;
        return;
    }
    if ((size_t)n < sizeof small) {
        ga__sb_put(sb, small, (size_t)n);
        return;
    }
    ga__sb_reserve(sb, (size_t)n);
    if (sb->failed) return;
    va_start(ap, format);
    vsnprintf(sb->data + sb->size, (size_t)n + 1, format, ap);
    va_end(ap);
    sb->size += (size_t)n;
}
static void ga__sb_pad(ga__sb* sb, size_t align, char fill) {
    while (!sb->failed && sb->size % align) ga__sb_put(sb, &fill, 1);
}
static void ga__sb_free(ga__sb* sb) {
    ga__free(sb->allocator, sb->data);
    sb->data = NULL;
    sb->size = sb->capacity = 0;
}
/* Takes the string (NUL-terminated) out of the builder. */
static char* ga__sb_take(ga__sb* sb) {
    if (sb->failed) return NULL;
    if (!sb->data) ga__sb_reserve(sb, 0);
    char* s = sb->data;
    sb->data = NULL;
    sb->size = sb->capacity = 0;
    return s;
}

/* ---- reading the original JSON ----------------------------------------------------------------- */

static uint32_t ga__opt_member(const ga_json* j, uint32_t object, const char* key) {
    if (object >= j->count || j->tokens[object].type != GA_JSON_OBJECT) return 0;
    uint32_t k = object + 1;
    for (uint32_t m = 0; m < j->tokens[object].size; m++) {
        if (ga__json_equals(j, k, key)) return k + 1;
        k = j->tokens[k + 1].next;
    }
    return 0;
}
static bool ga__opt_int(const ga_json* j, uint32_t token, int64_t* out) {
    double v;
    if (token == 0 || !ga__json_number(j, token, &v) || v != floor(v) || fabs(v) > 9e15) return false;
    *out = (int64_t)v;
    return true;
}
static int64_t ga__opt_int_or(const ga_json* j, uint32_t token, int64_t fallback) {
    int64_t v;
    return ga__opt_int(j, token, &v) ? v : fallback;
}
/* The source text of a value (strings with their quotes). */
static void ga__opt_span(const ga_json* j, uint32_t token, size_t* start, size_t* end) {
    const ga_json_token* t = &j->tokens[token];
    bool quoted = t->type == GA_JSON_STRING;
    *start = t->start - (quoted ? 1u : 0u);
    *end = t->end + (quoted ? 1u : 0u);
}
static void ga__sb_token(ga__sb* sb, const ga_json* j, uint32_t token) {
    size_t s, e;
    ga__opt_span(j, token, &s, &e);
    ga__sb_put(sb, j->text + s, e - s);
}
/* Element tokens of an array (count = its size); NULL when not an array. */
static uint32_t* ga__opt_elements(const ga_allocator* a, const ga_json* j, uint32_t array, uint32_t* count) {
    *count = 0;
    if (array == 0 || j->tokens[array].type != GA_JSON_ARRAY) return NULL;
    uint32_t n = j->tokens[array].size;
    uint32_t* e = (uint32_t*)ga__alloc_array(a, n + 1, sizeof(uint32_t));
    if (!e) return NULL;
    uint32_t k = array + 1;
    for (uint32_t i = 0; i < n; i++) {
        e[i] = k;
        k = j->tokens[k].next;
    }
    *count = n;
    return e;
}

/* An object copied with some members replaced (value text) or removed (value NULL); members not
 * present are appended. Without patches that apply, the original text is copied as it is. */
typedef struct ga__opt_patch {
    const char* key;
    const char* value;
} ga__opt_patch;

static void ga__sb_object(ga__sb* sb, const ga_json* j, uint32_t object, const ga__opt_patch* patches, size_t n) {
    bool any = false;
    for (size_t p = 0; p < n; p++) any = any || ga__opt_member(j, object, patches[p].key) || patches[p].value;
    if (!any) {
        ga__sb_token(sb, j, object);
        return;
    }
    ga__sb_str(sb, "{");
    bool first = true;
    uint32_t k = object + 1;
    for (uint32_t m = 0; m < j->tokens[object].size; m++) {
        const ga__opt_patch* hit = NULL;
        for (size_t p = 0; p < n; p++)
            if (ga__json_equals(j, k, patches[p].key)) hit = &patches[p];
        if (!hit || hit->value) {
            if (!first) ga__sb_str(sb, ",");
            first = false;
            size_t ks, ke, vs, ve;
            ga__opt_span(j, k, &ks, &ke);
            ga__opt_span(j, k + 1, &vs, &ve);
            if (hit) {
                ga__sb_put(sb, j->text + ks, ke - ks);
                ga__sb_str(sb, ":");
                ga__sb_str(sb, hit->value);
            } else {
                ga__sb_put(sb, j->text + ks, ve - ks);
            }
        }
        k = j->tokens[k + 1].next;
    }
    for (size_t p = 0; p < n; p++) {
        if (!patches[p].value || ga__opt_member(j, object, patches[p].key)) continue;
        if (!first) ga__sb_str(sb, ",");
        first = false;
        ga__sb_fmt(sb, "\"%s\":%s", patches[p].key, patches[p].value);
    }
    ga__sb_str(sb, "}");
}

static void ga__sb_base64(ga__sb* sb, const uint8_t* data, size_t n) {
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    ga__sb_reserve(sb, (n + 2) / 3 * 4);
    for (size_t i = 0; i < n && !sb->failed; i += 3) {
        uint32_t v = (uint32_t)data[i] << 16;
        if (i + 1 < n) v |= (uint32_t)data[i + 1] << 8;
        if (i + 2 < n) v |= data[i + 2];
        char out[4] = {alphabet[(v >> 18) & 63], alphabet[(v >> 12) & 63], i + 1 < n ? alphabet[(v >> 6) & 63] : '=',
                       i + 2 < n ? alphabet[v & 63] : '='};
        ga__sb_put(sb, out, 4);
    }
}

/* ---- the job ---------------------------------------------------------------------------------- */

enum { GA__OPT_KEEP = 0, GA__OPT_OWNED = 1 };

typedef struct ga__opt_range {
    uint64_t start, end, new_start;
} ga__opt_range;

typedef struct ga__opt_buffer {
    ga__sb bytes;          /* new contents */
    ga__opt_range* ranges; /* kept ranges, sorted and merged, with their new offsets */
    uint32_t range_count;
    bool rewritten; /* bytes replace the buffer */
} ga__opt_buffer;

typedef struct ga__opt_error_list {
    char** items;
    uint32_t count, capacity;
    bool failed;
    const ga_allocator* allocator;
} ga__opt_error_list;

static void ga__opt_collect_error(void* user, const ga_diagnostic* d) {
    ga__opt_error_list* list = (ga__opt_error_list*)user;
    if (d->severity != GA_SEVERITY_ERROR || list->failed) return;
    if (list->count == list->capacity) {
        uint32_t cap = list->capacity ? list->capacity * 2 : 16;
        char** items = (char**)ga__alloc_array(list->allocator, cap, sizeof(char*));
        if (!items) {
            list->failed = true;
            return;
        }
        if (list->count) memcpy(items, list->items, list->count * sizeof(char*));
        ga__free(list->allocator, list->items);
        list->items = items;
        list->capacity = cap;
    }
    char text[512];
    snprintf(text, sizeof text, "%s at %s: %s", d->code ? d->code : "", d->pointer ? d->pointer : "",
             d->message ? d->message : "");
    size_t n = strlen(text);
    char* copy = (char*)ga__alloc(list->allocator, n + 1);
    if (!copy) {
        list->failed = true;
        return;
    }
    memcpy(copy, text, n + 1);
    list->items[list->count++] = copy;
}
static void ga__opt_errors_free(ga__opt_error_list* list) {
    for (uint32_t i = 0; i < list->count; i++) ga__free(list->allocator, list->items[i]);
    ga__free(list->allocator, list->items);
    memset(list, 0, sizeof *list);
}

/* The memory behind a ga_optimize_output. */
typedef struct ga__opt_owner {
    ga_optimize_output out;
    ga_optimize_file* files;
    ga_optimize_clip* clips;
    char** names;
} ga__opt_owner;

/* External buffers handed to the loader of the output (verification). */
typedef struct ga__opt_files {
    const ga_optimize_file* files;
    uint32_t count;
} ga__opt_files;

static ga_result ga__opt_read_file(void* user, const ga_allocator* alloc, const char* base_dir, const char* uri_path,
                                   uint64_t max_size, void** data, size_t* size) {
    (void)base_dir;
    const ga__opt_files* f = (const ga__opt_files*)user;
    for (uint32_t i = 0; i < f->count; i++) {
        if (strcmp(f->files[i].uri, uri_path) != 0) continue;
        size_t n = f->files[i].size < max_size ? f->files[i].size : (size_t)max_size;
        void* copy = ga__alloc(alloc, n);
        if (!copy) return GA_ERROR_OUT_OF_MEMORY;
        if (n) memcpy(copy, f->files[i].data, n);
        *data = copy;
        *size = n;
        return GA_SUCCESS;
    }
    return GA_ERROR_IO;
}

typedef struct ga__opt_job {
    const ga_optimize_options* options;
    ga_allocator allocator;
    ga_diag_sink sink;
    double max_error, shell;
    const ga_document* doc;
    ga_json json;
    const uint8_t* glb_bin;
    bool is_glb;
    /* top-level values */
    uint32_t t_animations, t_accessors, t_views, t_buffers, t_used, t_required;
    uint32_t *accessor_tokens, *view_tokens, *buffer_tokens, *animation_tokens;
    uint32_t accessor_tokens_n, view_tokens_n, buffer_tokens_n, animation_tokens_n;
    uint8_t *acc_state, *view_state;
    uint64_t* view_stored; /* bytes a view occupies (compressed length for meshopt views) */
    ga__opt_clip* clips;   /* per animation; track_count 0 and optimized 0 = copied */
    uint8_t* optimized;
    ga__opt_buffer* buffers;
    uint32_t buffer_count; /* input buffers */
    bool compact;          /* buffers may be compacted */
} ga__opt_job;

static ga_result ga__opt_fail(ga__opt_job* job, ga_result r, const char* code, const char* message) {
    ga__report(&job->sink, GA_SEVERITY_ERROR, code, "", "%s", message);
    return r;
}

/* Marks indices held by integers inside "extensions" / "extras" anywhere outside the arrays this
 * rewrite understands (unknown extensions may hold accessor or bufferView indices), and views of
 * images; finds whether anything else addresses buffer bytes (then buffers are not compacted). */
static void ga__opt_scan_foreign(ga__opt_job* job, uint8_t* acc_keep, uint8_t* view_keep) {
    const ga_json* j = &job->json;
    uint32_t k = 1;
    for (uint32_t m = 0; m < j->tokens[0].size; m++) {
        uint32_t value = k + 1, end = j->tokens[value].next;
        bool known = ga__json_equals(j, k, "animations") || ga__json_equals(j, k, "accessors") ||
                     ga__json_equals(j, k, "bufferViews") || ga__json_equals(j, k, "buffers");
        bool images = ga__json_equals(j, k, "images");
        if (!known) {
            uint32_t inside_until = 0;
            for (uint32_t t = value; t < end; t++) {
                const ga_json_token* tok = &j->tokens[t];
                if (tok->type == GA_JSON_STRING && t + 1 < end && j->tokens[t + 1].start > tok->end &&
                    j->text[tok->end + 1] != ',' && j->text[tok->end + 1] != ']') {
                    /* a key (followed by ':' after optional whitespace): the test above is cheap and
                     * conservative; keys are strings followed by a value */
                }
                if (ga__json_equals(j, t, "extensions") || ga__json_equals(j, t, "extras")) {
                    if (t + 1 < end && j->tokens[t + 1].next > inside_until) inside_until = j->tokens[t + 1].next;
                }
                if (ga__json_equals(j, t, "byteOffset") || ga__json_equals(j, t, "buffer")) job->compact = false;
                if (images && ga__json_equals(j, t, "bufferView")) {
                    int64_t v;
                    if (ga__opt_int(j, t + 1, &v) && v >= 0 && (uint64_t)v < job->doc->buffer_view_count)
                        view_keep[v] = 1;
                }
                int64_t v;
                if (t < inside_until && tok->type == GA_JSON_NUMBER && ga__opt_int(j, t, &v) && v >= 0) {
                    if ((uint64_t)v < job->doc->accessor_count) acc_keep[v] = 1;
                    if ((uint64_t)v < job->doc->buffer_view_count) view_keep[v] = 1;
                }
            }
        }
        k = end;
    }
}

/* The EXT/KHR_meshopt_compression object of bufferView token `view`, or 0. */
static uint32_t ga__opt_meshopt_ext(const ga_json* j, uint32_t view) {
    uint32_t ext = ga__opt_member(j, view, "extensions");
    uint32_t m = ga__opt_member(j, ext, "EXT_meshopt_compression");
    if (!m) m = ga__opt_member(j, ext, "KHR_meshopt_compression");
    return m;
}

static ga_result ga__opt_ownership(ga__opt_job* job) {
    const ga_document* d = job->doc;
    const ga_allocator* al = &job->allocator;
    uint8_t* acc_keep = (uint8_t*)ga__calloc_array(al, d->accessor_count + 1, 1);
    uint8_t* acc_used = (uint8_t*)ga__calloc_array(al, d->accessor_count + 1, 1);
    uint8_t* view_keep = (uint8_t*)ga__calloc_array(al, d->buffer_view_count + 1, 1);
    uint8_t* view_used = (uint8_t*)ga__calloc_array(al, d->buffer_view_count + 1, 1);
    job->acc_state = (uint8_t*)ga__calloc_array(al, d->accessor_count + 1, 1);
    job->view_state = (uint8_t*)ga__calloc_array(al, d->buffer_view_count + 1, 1);
    if (!acc_keep || !acc_used || !view_keep || !view_used || !job->acc_state || !job->view_state) {
        ga__free(al, acc_keep);
        ga__free(al, acc_used);
        ga__free(al, view_keep);
        ga__free(al, view_used);
        return GA_ERROR_OUT_OF_MEMORY;
    }
#define GA__MARK(array, index, limit)                                                                                  \
    do {                                                                                                               \
        if ((index) >= 0 && (uint64_t)(index) < (limit)) (array)[index] = 1;                                           \
    } while (0)
    for (uint32_t m = 0; m < d->mesh_count; m++)
        for (uint32_t p = 0; p < d->meshes[m].primitive_count; p++) {
            const ga_primitive* pr = &d->meshes[m].primitives[p];
            GA__MARK(acc_keep, pr->indices, d->accessor_count);
            for (uint32_t a = 0; a < pr->attribute_count; a++)
                GA__MARK(acc_keep, pr->attributes[a].accessor, d->accessor_count);
            for (uint32_t t = 0; t < pr->target_count; t++)
                for (uint32_t a = 0; a < pr->targets[t].attribute_count; a++)
                    GA__MARK(acc_keep, pr->targets[t].attributes[a].accessor, d->accessor_count);
        }
    for (uint32_t s = 0; s < d->skin_count; s++)
        GA__MARK(acc_keep, d->skins[s].inverse_bind_matrices, d->accessor_count);
    for (uint32_t a = 0; a < d->animation_count; a++)
        for (uint32_t s = 0; s < d->animations[a].sampler_count; s++) {
            const ga_animation_sampler* sm = &d->animations[a].samplers[s];
            uint8_t* mark = job->optimized[a] ? acc_used : acc_keep;
            GA__MARK(mark, sm->input, d->accessor_count);
            GA__MARK(mark, sm->output, d->accessor_count);
        }
    ga__opt_scan_foreign(job, acc_keep, view_keep);
    for (uint32_t i = 0; i < d->accessor_count; i++) {
        job->acc_state[i] = acc_used[i] && !acc_keep[i] ? GA__OPT_OWNED : GA__OPT_KEEP;
        const ga_accessor* ac = &d->accessors[i];
        uint8_t* mark = job->acc_state[i] == GA__OPT_OWNED ? view_used : view_keep;
        GA__MARK(mark, ac->buffer_view, d->buffer_view_count);
        if (ac->sparse.count) {
            GA__MARK(view_keep, ac->sparse.indices_buffer_view, d->buffer_view_count);
            GA__MARK(view_keep, ac->sparse.values_buffer_view, d->buffer_view_count);
        }
    }
    for (uint32_t v = 0; v < d->buffer_view_count; v++)
        job->view_state[v] = view_used[v] && !view_keep[v] ? GA__OPT_OWNED : GA__OPT_KEEP;
#undef GA__MARK
    ga__free(al, acc_keep);
    ga__free(al, acc_used);
    ga__free(al, view_keep);
    ga__free(al, view_used);
    return GA_SUCCESS;
}

static int ga__opt_cmp_range(const void* a, const void* b) {
    const ga__opt_range *x = (const ga__opt_range*)a, *y = (const ga__opt_range*)b;
    return (x->start > y->start) - (x->start < y->start);
}

/* Kept byte ranges of every loaded buffer, packed in order (each keeps its offset mod 16). */
static ga_result ga__opt_compact(ga__opt_job* job) {
    const ga_document* d = job->doc;
    const ga_json* j = &job->json;
    const ga_allocator* al = &job->allocator;
    for (uint32_t b = 0; b < job->buffer_count; b++) {
        const ga_buffer* buf = &d->buffers[b];
        ga__opt_buffer* ob = &job->buffers[b];
        if (!buf->data) continue;
        uint32_t n = 0;
        ga__opt_range* r = (ga__opt_range*)ga__alloc_array(al, 2 * (size_t)d->buffer_view_count + 1, sizeof *r);
        if (!r) return GA_ERROR_OUT_OF_MEMORY;
        if (!job->compact) {
            r[n].start = 0;
            r[n].end = buf->byte_length;
            n = 1;
        } else {
            for (uint32_t v = 0; v < d->buffer_view_count; v++) {
                if (job->view_state[v] != GA__OPT_KEEP) continue;
                const ga_buffer_view* bv = &d->buffer_views[v];
                if (bv->buffer == (int32_t)b && bv->byte_length) {
                    r[n].start = bv->byte_offset;
                    r[n].end = bv->byte_offset + bv->byte_length;
                    n++;
                }
                uint32_t ext = v < job->view_tokens_n ? ga__opt_meshopt_ext(j, job->view_tokens[v]) : 0;
                if (ext && ga__opt_int_or(j, ga__opt_member(j, ext, "buffer"), -1) == (int64_t)b) {
                    int64_t off = ga__opt_int_or(j, ga__opt_member(j, ext, "byteOffset"), 0);
                    int64_t len = ga__opt_int_or(j, ga__opt_member(j, ext, "byteLength"), 0);
                    if (off >= 0 && len > 0 && (uint64_t)(off + len) <= buf->byte_length) {
                        r[n].start = (uint64_t)off;
                        r[n].end = (uint64_t)(off + len);
                        n++;
                    }
                }
            }
        }
        qsort(r, n, sizeof *r, ga__opt_cmp_range);
        uint32_t m = 0;
        for (uint32_t i = 0; i < n; i++) {
            if (m && r[i].start <= r[m - 1].end) {
                if (r[i].end > r[m - 1].end) r[m - 1].end = r[i].end;
            } else {
                r[m++] = r[i];
            }
        }
        ob->bytes.allocator = al;
        for (uint32_t i = 0; i < m; i++) {
            uint64_t pad = (r[i].start % 16 + 16 - ob->bytes.size % 16) % 16;
            static const char zeros[16] = {0};
            ga__sb_put(&ob->bytes, zeros, (size_t)pad);
            r[i].new_start = ob->bytes.size;
            ga__sb_put(&ob->bytes, buf->data + r[i].start, (size_t)(r[i].end - r[i].start));
        }
        if (ob->bytes.size == 0) ga__sb_put(&ob->bytes, "\0\0\0", 4); /* a buffer has at least one byte */
        ob->ranges = r;
        ob->range_count = m;
        ob->rewritten = true;
        if (ob->bytes.failed) return GA_ERROR_OUT_OF_MEMORY;
    }
    return GA_SUCCESS;
}

/* New offset of a kept byte offset of buffer b (unchanged for buffers not rewritten). */
static uint64_t ga__opt_map(const ga__opt_job* job, int64_t buffer, uint64_t offset) {
    if (buffer < 0 || (uint64_t)buffer >= job->buffer_count || !job->buffers[buffer].rewritten) return offset;
    const ga__opt_buffer* ob = &job->buffers[buffer];
    for (uint32_t i = 0; i < ob->range_count; i++)
        if (offset >= ob->ranges[i].start && offset <= ob->ranges[i].end)
            return offset - ob->ranges[i].start + ob->ranges[i].new_start;
    return offset;
}

/* ---- the new animation data ---------------------------------------------------------------------- */

typedef struct ga__opt_out {
    char** accessor_json; /* new accessor objects, in order */
    uint32_t accessor_count, accessor_capacity;
    char** view_json;
    uint32_t view_count, view_capacity;
    uint64_t* view_bytes;      /* stored bytes per new view */
    uint32_t* clip_first_view; /* per animation: first new view, count */
    uint32_t* clip_view_count;
    uint64_t fallback_bytes; /* meshopt: decoded bytes the fallback buffer declares */
    uint32_t meshopt_views;  /* views actually compressed */
} ga__opt_out;

static bool ga__opt_push(const ga_allocator* al, char*** items, uint32_t* count, uint32_t* capacity, char* item) {
    if (!item) return false;
    if (*count == *capacity) {
        uint32_t cap = *capacity ? *capacity * 2 : 32;
        char** next = (char**)ga__alloc_array(al, cap, sizeof(char*));
        if (!next) {
            ga__free(al, item);
            return false;
        }
        if (*count) memcpy(next, *items, *count * sizeof(char*));
        ga__free(al, *items);
        *items = next;
        *capacity = cap;
    }
    (*items)[(*count)++] = item;
    return true;
}

/* Component bytes of one stored value. */
static void ga__opt_store(ga__sb* sb, const ga__opt_track* t, const float* v, size_t n) {
    for (size_t i = 0; i < n; i++) {
        double x = v[i];
        switch (t->component_type) {
        case GA_COMPONENT_BYTE: {
            int8_t c = (int8_t)nearbyint(fmax(-1.0, fmin(1.0, x)) * 127.0);
            ga__sb_put(sb, &c, 1);
            break;
        }
        case GA_COMPONENT_SHORT: {
            int16_t c = (int16_t)nearbyint(fmax(-1.0, fmin(1.0, x)) * 32767.0);
            ga__sb_put(sb, &c, 2);
            break;
        }
        case GA_COMPONENT_UNSIGNED_BYTE: {
            uint8_t c = (uint8_t)nearbyint(fmax(0.0, fmin(1.0, x)) * 255.0);
            ga__sb_put(sb, &c, 1);
            break;
        }
        case GA_COMPONENT_UNSIGNED_SHORT: {
            uint16_t c = (uint16_t)nearbyint(fmax(0.0, fmin(1.0, x)) * 65535.0);
            ga__sb_put(sb, &c, 2);
            break;
        }
        default: {
            float f = v[i];
            ga__sb_put(sb, &f, 4);
            break;
        }
        }
    }
}

static const char* ga__opt_type_name(uint32_t components, ga_path path) {
    if (path == GA_PATH_WEIGHTS) return "SCALAR";
    return components == 4 ? "VEC4" : "VEC3";
}

/* Appends one meshopt-compressed stream (count elements of `stride` bytes in raw) to `bin`; writes the
 * view JSON. */
static bool ga__opt_meshopt_view(ga__opt_job* job, ga__opt_out* out, ga__sb* bin, uint32_t bin_buffer,
                                 uint32_t fallback_buffer, const uint8_t* raw, size_t count, size_t stride,
                                 const char* filter) {
#if GA_WITH_MESHOPT
    const ga_allocator* al = &job->allocator;
    size_t bound = meshopt_encodeVertexBufferBound(count, stride);
    uint8_t* enc = (uint8_t*)ga__alloc(al, bound);
    if (!enc) return false;
    size_t n = meshopt_encodeVertexBuffer(enc, bound, raw, count, stride);
    ga__sb_pad(bin, 4, 0);
    size_t at = bin->size;
    ga__sb view = {0};
    view.allocator = al;
    uint64_t decoded = (uint64_t)count * stride;
    if (n >= decoded) {
        /* the codec does not pay for so few bytes: store the filtered values decoded, plainly */
        memcpy(enc, raw, (size_t)decoded);
        if (filter && strcmp(filter, "QUATERNION") == 0) meshopt_decodeFilterQuat(enc, count, stride);
        if (filter && strcmp(filter, "EXPONENTIAL") == 0) meshopt_decodeFilterExp(enc, count, stride);
        ga__sb_put(bin, enc, (size_t)decoded);
        ga__free(al, enc);
        ga__sb_fmt(&view, "{\"buffer\":%u,\"byteOffset\":%zu,\"byteLength\":%llu}", bin_buffer, at,
                   (unsigned long long)decoded);
        n = (size_t)decoded;
    } else {
        ga__sb_put(bin, enc, n);
        ga__free(al, enc);
        ga__sb_fmt(&view,
                   "{\"buffer\":%u,\"byteOffset\":%llu,\"byteLength\":%llu,\"extensions\":{\"EXT_meshopt_compression\":"
                   "{\"buffer\":%u,\"byteOffset\":%zu,\"byteLength\":%zu,\"byteStride\":%zu,\"count\":%zu,\"mode\":"
                   "\"ATTRIBUTES\"",
                   fallback_buffer, (unsigned long long)out->fallback_bytes, (unsigned long long)decoded, bin_buffer,
                   at, n, stride, count);
        if (filter) ga__sb_fmt(&view, ",\"filter\":\"%s\"", filter);
        ga__sb_str(&view, "}}}");
        out->fallback_bytes += (decoded + 3) / 4 * 4;
        out->meshopt_views++;
    }
    uint32_t index = out->view_count;
    if (!ga__opt_push(al, &out->view_json, &out->view_count, &out->view_capacity, ga__sb_take(&view))) return false;
    uint64_t* bytes = (uint64_t*)ga__alloc_array(al, out->view_count, sizeof(uint64_t));
    if (!bytes) return false;
    if (index) memcpy(bytes, out->view_bytes, index * sizeof(uint64_t));
    ga__free(al, out->view_bytes);
    out->view_bytes = bytes;
    bytes[index] = n;
    return !bin->failed;
#else
    (void)job, (void)out, (void)bin, (void)bin_buffer, (void)fallback_buffer, (void)raw, (void)count, (void)stride,
        (void)filter;
    return false;
#endif
}

enum { GA__OPT_MAX_GROUPS = 16 };

/* Appends the accessors, views and data of optimized animation `a`; `first_accessor` is the index the
 * first new accessor will get; writes the sampler/channel indices into sampler_input/output. */
/* Index of the k-th new entry: the owned slots first, then appended after the input's entries. */
typedef struct ga__opt_slots {
    const uint32_t* owned;
    uint32_t owned_count, base;
} ga__opt_slots;
static uint32_t ga__opt_slot(const ga__opt_slots* s, uint32_t k) {
    return k < s->owned_count ? s->owned[k] : s->base + (k - s->owned_count);
}

/* Entries of a rewritten accessors / bufferViews array: up to the last kept entry and the last slot
 * that one of the `new_count` new entries fills. */
static uint32_t ga__opt_array_length(const uint8_t* state, uint32_t count, const ga__opt_slots* slots,
                                     uint32_t new_count) {
    uint32_t length = 0;
    for (uint32_t i = 0; i < count; i++)
        if (state[i] == GA__OPT_KEEP) length = i + 1;
    for (uint32_t k = 0; k < new_count; k++)
        if (ga__opt_slot(slots, k) + 1 > length) length = ga__opt_slot(slots, k) + 1;
    return length;
}

/* The JSON of the new entry placed in `slot`, NULL when no new entry goes there. */
static const char* ga__opt_slot_text(const ga__opt_slots* slots, char* const* texts, uint32_t new_count,
                                     uint32_t slot) {
    for (uint32_t k = 0; k < new_count; k++)
        if (ga__opt_slot(slots, k) == slot) return texts[k];
    return NULL;
}

/* meshopt: the streams of one clip that share a layout (element stride and filter) go into one
 * compressed bufferView, each track's accessor at its byteOffset: one codec header and tail per
 * layout instead of per track, and neighbouring tracks' keys are deltas of each other. */
typedef struct ga__opt_group {
    ga__sb raw;
    size_t stride;
    const char* filter;
    uint32_t view;
} ga__opt_group;

static ga__opt_group* ga__opt_group_for(ga__opt_group* groups, uint32_t* count, size_t stride, const char* filter,
                                        const ga_allocator* al) {
    for (uint32_t g = 0; g < *count; g++)
        if (groups[g].stride == stride &&
            (groups[g].filter == filter || (groups[g].filter && filter && strcmp(groups[g].filter, filter) == 0)))
            return &groups[g];
    if (*count == GA__OPT_MAX_GROUPS) return NULL;
    ga__opt_group* g = &groups[(*count)++];
    memset(g, 0, sizeof *g);
    g->raw.allocator = al;
    g->stride = stride;
    g->filter = filter;
    return g;
}

static bool ga__opt_emit_clip_meshopt(ga__opt_job* job, ga__opt_out* out, const ga__opt_clip* clip, ga__sb* bin,
                                      uint32_t bin_buffer, uint32_t fallback_buffer,
                                      const ga__opt_slots* accessor_slots, const ga__opt_slots* view_slots,
                                      uint32_t* input_of, uint32_t* output_of) {
    const ga_allocator* al = &job->allocator;
    ga__opt_group groups[GA__OPT_MAX_GROUPS];
    uint32_t group_count = 0;
    uint32_t n = clip->track_count;
    size_t* offsets = (size_t*)ga__alloc_array(al, 2 * (size_t)n + 1, sizeof(size_t));
    uint8_t* group_of = (uint8_t*)ga__alloc_array(al, 2 * (size_t)n + 1, 1);
    uint32_t* shared_with = (uint32_t*)ga__alloc_array(al, (size_t)n + 1, sizeof(uint32_t));
    bool ok = offsets && group_of && shared_with;
    /* 1. the streams, grouped by layout: times (float, no filter) first */
    for (uint32_t i = 0; ok && i < n; i++) {
        const ga__opt_track* t = &clip->tracks[i];
        shared_with[i] = UINT32_MAX;
        for (uint32_t p = 0; p < i && shared_with[i] == UINT32_MAX; p++)
            if (clip->tracks[p].key_count == t->key_count &&
                memcmp(clip->tracks[p].times, t->times, t->key_count * sizeof(float)) == 0)
                shared_with[i] = p;
        if (shared_with[i] == UINT32_MAX) {
            ga__opt_group* g = ga__opt_group_for(groups, &group_count, 4, NULL, al);
            ok = g != NULL;
            if (ok) {
                group_of[2 * i] = (uint8_t)(g - groups);
                offsets[2 * i] = g->raw.size;
                ga__sb_put(&g->raw, t->times, (size_t)t->key_count * 4);
            }
        }
        size_t count = 0, stride = 0;
        const char* filter = NULL;
        uint8_t* data = ok ? ga__opt_meshopt_stream(al, t, &count, &stride, &filter) : NULL;
        ga__opt_group* g = data ? ga__opt_group_for(groups, &group_count, stride, filter, al) : NULL;
        ok = g != NULL;
        if (ok) {
            group_of[2 * i + 1] = (uint8_t)(g - groups);
            offsets[2 * i + 1] = g->raw.size;
            ga__sb_put(&g->raw, data, count * stride);
        }
        ga__free(al, data);
    }
    /* 2. one view per layout */
    for (uint32_t g = 0; ok && g < group_count; g++) {
        ok = !groups[g].raw.failed &&
             ga__opt_meshopt_view(job, out, bin, bin_buffer, fallback_buffer, (const uint8_t*)groups[g].raw.data,
                                  groups[g].raw.size / groups[g].stride, groups[g].stride, groups[g].filter);
        groups[g].view = ok ? ga__opt_slot(view_slots, out->view_count - 1) : 0;
    }
    /* 3. the accessors: each track's times (unless shared) and values */
    for (uint32_t i = 0; ok && i < n; i++) {
        const ga__opt_track* t = &clip->tracks[i];
        for (int pass = 0; ok && pass < 2; pass++) {
            if (pass == 0 && shared_with[i] != UINT32_MAX) {
                input_of[i] = input_of[shared_with[i]];
                continue;
            }
            ga__sb json = {0};
            json.allocator = al;
            uint32_t acc = out->accessor_count;
            size_t offset = offsets[2 * i + (size_t)pass];
            ga__sb_fmt(&json, "{\"bufferView\":%u,", groups[group_of[2 * i + (size_t)pass]].view);
            if (offset) ga__sb_fmt(&json, "\"byteOffset\":%zu,", offset);
            if (pass == 0) {
                ga__sb_fmt(&json,
                           "\"componentType\":5126,\"count\":%u,\"type\":\"SCALAR\",\"min\":[%.9g],\"max\":[%.9g]}",
                           t->key_count, (double)t->times[0], (double)t->times[t->key_count - 1]);
                input_of[i] = ga__opt_slot(accessor_slots, acc);
            } else {
                size_t floats =
                    (size_t)t->key_count * t->components * (t->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
                size_t count = floats / (t->path == GA_PATH_WEIGHTS ? 1 : t->components);
                ga__sb_fmt(&json, "\"componentType\":%u,", t->component_type);
                if (t->normalized) ga__sb_str(&json, "\"normalized\":true,");
                ga__sb_fmt(&json, "\"count\":%zu,\"type\":\"%s\"}", count, ga__opt_type_name(t->components, t->path));
                output_of[i] = ga__opt_slot(accessor_slots, acc);
            }
            ok = ga__opt_push(al, &out->accessor_json, &out->accessor_count, &out->accessor_capacity,
                              ga__sb_take(&json));
        }
    }
    for (uint32_t g = 0; g < group_count; g++) ga__sb_free(&groups[g].raw);
    ga__free(al, offsets);
    ga__free(al, group_of);
    ga__free(al, shared_with);
    return ok && !bin->failed;
}

static bool ga__opt_emit_clip(ga__opt_job* job, ga__opt_out* out, uint32_t a, ga__sb* bin, uint32_t bin_buffer,
                              uint32_t fallback_buffer, const ga__opt_slots* accessor_slots,
                              const ga__opt_slots* view_slots, uint32_t* input_of, uint32_t* output_of) {
    const ga_allocator* al = &job->allocator;
    const ga__opt_clip* clip = &job->clips[a];
    bool meshopt = job->options->meshopt != 0;
    uint32_t view_first = out->view_count;
    out->clip_first_view[a] = view_first;
    if (meshopt) {
        bool ok = ga__opt_emit_clip_meshopt(job, out, clip, bin, bin_buffer, fallback_buffer, accessor_slots,
                                            view_slots, input_of, output_of);
        out->clip_view_count[a] = out->view_count - view_first;
        return ok;
    }
    /* one view per clip */
    ga__sb_pad(bin, 16, 0);
    uint64_t clip_start = bin->size;
    for (uint32_t i = 0; i < clip->track_count; i++) {
        const ga__opt_track* t = &clip->tracks[i];
        /* shared times: an earlier track with the same keys */
        uint32_t shared = UINT32_MAX;
        for (uint32_t p = 0; p < i && shared == UINT32_MAX; p++) {
            const ga__opt_track* q = &clip->tracks[p];
            if (q->key_count == t->key_count && memcmp(q->times, t->times, t->key_count * sizeof(float)) == 0)
                shared = input_of[p];
        }
        for (int pass = 0; pass < 2; pass++) {
            if (pass == 0 && shared != UINT32_MAX) {
                input_of[i] = shared;
                continue;
            }
            uint32_t acc = out->accessor_count;
            ga__sb json = {0};
            json.allocator = al;
            uint32_t view = 0;
            uint64_t offset = 0;
            size_t floats = pass == 0 ? t->key_count
                                      : (size_t)t->key_count * t->components *
                                            (t->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
            size_t align = pass == 0 ? 4 : (t->component_type == GA_COMPONENT_FLOAT ? 4 : 4);
            ga__sb_pad(bin, align, 0);
            offset = bin->size - clip_start;
            if (pass == 0) {
                ga__opt_track times = *t;
                times.component_type = GA_COMPONENT_FLOAT;
                ga__opt_store(bin, &times, t->times, t->key_count);
            } else {
                ga__opt_store(bin, t, t->values, floats);
            }
            view = ga__opt_slot(view_slots, view_first);
            if (pass == 0) {
                ga__sb_fmt(&json, "{\"bufferView\":%u,", view);
                if (offset) ga__sb_fmt(&json, "\"byteOffset\":%llu,", (unsigned long long)offset);
                ga__sb_fmt(&json,
                           "\"componentType\":5126,\"count\":%u,\"type\":\"SCALAR\",\"min\":[%.9g],\"max\":[%.9g]}",
                           t->key_count, (double)t->times[0], (double)t->times[t->key_count - 1]);
                input_of[i] = ga__opt_slot(accessor_slots, acc);
            } else {
                uint32_t comp_per = t->path == GA_PATH_WEIGHTS ? 1 : t->components;
                size_t count = floats / comp_per;
                ga__sb_fmt(&json, "{\"bufferView\":%u,", view);
                if (offset) ga__sb_fmt(&json, "\"byteOffset\":%llu,", (unsigned long long)offset);
                ga__sb_fmt(&json, "\"componentType\":%u,", t->component_type);
                if (t->normalized) ga__sb_str(&json, "\"normalized\":true,");
                ga__sb_fmt(&json, "\"count\":%zu,\"type\":\"%s\"}", count, ga__opt_type_name(t->components, t->path));
                output_of[i] = ga__opt_slot(accessor_slots, acc);
            }
            if (!ga__opt_push(al, &out->accessor_json, &out->accessor_count, &out->accessor_capacity,
                              ga__sb_take(&json)))
                return false;
        }
    }
    {
        uint64_t length = bin->size - clip_start;
        ga__sb view = {0};
        view.allocator = al;
        ga__sb_fmt(&view, "{\"buffer\":%u,", bin_buffer);
        if (clip_start) ga__sb_fmt(&view, "\"byteOffset\":%llu,", (unsigned long long)clip_start);
        ga__sb_fmt(&view, "\"byteLength\":%llu}", (unsigned long long)(length ? length : 1));
        if (!length) ga__sb_put(bin, "", 1);
        uint32_t index = out->view_count;
        if (!ga__opt_push(al, &out->view_json, &out->view_count, &out->view_capacity, ga__sb_take(&view))) return false;
        uint64_t* bytes = (uint64_t*)ga__alloc_array(al, out->view_count, sizeof(uint64_t));
        if (!bytes) return false;
        if (index) memcpy(bytes, out->view_bytes, index * sizeof(uint64_t));
        ga__free(al, out->view_bytes);
        out->view_bytes = bytes;
        bytes[index] = length;
    }
    out->clip_view_count[a] = out->view_count - view_first;
    return !bin->failed;
}

/* ---- one attempt: build the output text and buffers ---------------------------------------------- */

typedef struct ga__opt_result {
    ga__sb file; /* .glb or .gltf */
    ga_optimize_file* files;
    uint32_t file_count;
    uint64_t* clip_bytes_after;
    uint64_t bytes_after;
} ga__opt_result;

static void ga__opt_result_free(const ga_allocator* al, ga__opt_result* r) {
    ga__sb_free(&r->file);
    for (uint32_t i = 0; r->files && i < r->file_count; i++) {
        ga__free(al, (void*)r->files[i].uri);
        ga__free(al, (void*)r->files[i].data);
    }
    ga__free(al, r->files);
    ga__free(al, r->clip_bytes_after);
    memset(r, 0, sizeof *r);
}

static char* ga__opt_strdup(const ga_allocator* al, const char* s) {
    size_t n = strlen(s);
    char* c = (char*)ga__alloc(al, n + 1);
    if (c) memcpy(c, s, n + 1);
    return c;
}

/* File name of the i-th external buffer: bin_name, then stem_1.ext, stem_2.ext, ... */
static char* ga__opt_file_name(const ga_allocator* al, const char* bin_name, uint32_t i) {
    char name[1024];
    if (i == 0) {
        snprintf(name, sizeof name, "%s", bin_name);
    } else {
        const char* dot = strrchr(bin_name, '.');
        size_t stem = dot ? (size_t)(dot - bin_name) : strlen(bin_name);
        snprintf(name, sizeof name, "%.*s_%u%s", (int)stem, bin_name, i, dot ? dot : "");
    }
    return ga__opt_strdup(al, name);
}

static void ga__opt_uri_json(ga__sb* sb, const char* uri) {
    ga__sb_str(sb, "\"");
    for (const char* p = uri; *p; p++) {
        if (*p == '"' || *p == '\\') ga__sb_str(sb, "\\");
        ga__sb_put(sb, p, 1);
    }
    ga__sb_str(sb, "\"");
}

/* Splices of the top-level object. */
typedef struct ga__opt_splice {
    uint32_t token; /* value token replaced, 0 = appended member */
    const char* key;
    char* text;
} ga__opt_splice;

static ga_result ga__opt_attempt(ga__opt_job* job, double tighten, const ga_rig* rig, ga__opt_result* res) {
    const ga_document* d = job->doc;
    const ga_json* j = &job->json;
    const ga_allocator* al = &job->allocator;
    const ga_optimize_options* o = job->options;
    ga_result r = GA_SUCCESS;
    memset(res, 0, sizeof *res);
    res->file.allocator = al;
    ga__opt_out out;
    memset(&out, 0, sizeof out);
    ga__opt_splice splices[8];
    uint32_t splice_count = 0;
    uint32_t *owned_acc = NULL, *owned_view = NULL, *input_of = NULL, *output_of = NULL;
    bool any_optimized = false;

    /* 1. reduce every animation */
    for (uint32_t a = 0; a < d->animation_count; a++) {
        ga__opt_params p;
        memset(&p, 0, sizeof p);
        p.max_error = job->max_error;
        p.shell = job->shell;
        p.meshopt = o->meshopt;
        p.tighten = tighten;
        p.allocator = job->allocator;
        p.sink = &job->sink;
        ga__opt_clip_free(al, &job->clips[a]);
        ga_result ar = ga__optimize_animation(d, rig, a, &p, &job->clips[a]);
        /* the per-node budgets are conservative: try looser starts while they pass and shrink the clip */
        for (int loosen = 0;
             ar == GA_SUCCESS && loosen < 2 && job->clips[a].passed && job->clips[a].position < 0.6 * job->max_error;
             loosen++) {
            ga__opt_clip trial;
            p.tighten *= 2.0;
            ga_result tr = ga__optimize_animation(d, rig, a, &p, &trial);
            if (tr != GA_SUCCESS && tr != GA_ERROR_UNSUPPORTED) return tr;
            bool better = tr == GA_SUCCESS && trial.passed &&
                          ga__opt_clip_cost(&trial, o->meshopt, al) < ga__opt_clip_cost(&job->clips[a], o->meshopt, al);
            if (better) {
                ga__opt_clip_free(al, &job->clips[a]);
                job->clips[a] = trial;
            } else {
                if (tr == GA_SUCCESS) ga__opt_clip_free(al, &trial);
                break;
            }
        }
        /* resampled to a uniform grid: a candidate, kept only when it passes and is smaller */
        if (ar == GA_SUCCESS && o->resample > 0) {
            ga__opt_clip trial;
            p.tighten = tighten;
            p.resample = o->resample;
            ga_result tr = ga__optimize_animation(d, rig, a, &p, &trial);
            if (tr != GA_SUCCESS && tr != GA_ERROR_UNSUPPORTED) return tr;
            bool better = tr == GA_SUCCESS && trial.passed &&
                          (!job->clips[a].passed || ga__opt_clip_cost(&trial, o->meshopt, al) <
                                                        ga__opt_clip_cost(&job->clips[a], o->meshopt, al));
            if (better) {
                ga__opt_clip_free(al, &job->clips[a]);
                job->clips[a] = trial;
            } else if (tr == GA_SUCCESS) {
                ga__opt_clip_free(al, &trial);
            }
        }
        job->optimized[a] = ar == GA_SUCCESS;
        if (ar == GA_SUCCESS) any_optimized = true;
        if (ar != GA_SUCCESS && ar != GA_ERROR_UNSUPPORTED) return ar;
    }
    /* 2. ownership, compaction */
    ga__free(al, job->acc_state);
    ga__free(al, job->view_state);
    job->acc_state = job->view_state = NULL;
    for (uint32_t b = 0; b < job->buffer_count; b++) {
        ga__sb_free(&job->buffers[b].bytes);
        ga__free(al, job->buffers[b].ranges);
        memset(&job->buffers[b], 0, sizeof job->buffers[b]);
    }
    job->compact = true;
    r = ga__opt_ownership(job);
    if (r == GA_SUCCESS) r = ga__opt_compact(job);
    if (r != GA_SUCCESS) return r;

    /* 3. where the new data goes */
    uint32_t buffer_total = job->buffer_count;
    uint32_t bin_buffer = 0;
    bool new_bin = false;
    if (job->buffer_count == 0 || !d->buffers[0].data) {
        new_bin = true;
        bin_buffer = job->buffer_count == 0 ? 0 : job->buffer_count;
        buffer_total++;
    }
    bool meshopt = o->meshopt && any_optimized;
    uint32_t fallback_buffer = meshopt ? buffer_total++ : 0;
    ga__sb new_bin_bytes = {0};
    new_bin_bytes.allocator = al;
    ga__sb* bin = new_bin ? &new_bin_bytes : &job->buffers[0].bytes;

    owned_acc = (uint32_t*)ga__alloc_array(al, d->accessor_count + 1, sizeof(uint32_t));
    owned_view = (uint32_t*)ga__alloc_array(al, d->buffer_view_count + 1, sizeof(uint32_t));
    out.clip_first_view = (uint32_t*)ga__calloc_array(al, d->animation_count + 1, sizeof(uint32_t));
    out.clip_view_count = (uint32_t*)ga__calloc_array(al, d->animation_count + 1, sizeof(uint32_t));
    res->clip_bytes_after = (uint64_t*)ga__calloc_array(al, d->animation_count + 1, sizeof(uint64_t));
    if (!owned_acc || !owned_view || !out.clip_first_view || !out.clip_view_count || !res->clip_bytes_after) {
        r = GA_ERROR_OUT_OF_MEMORY;
        goto done;
    }
    ga__opt_slots acc_slots = {owned_acc, 0, d->accessor_count};
    ga__opt_slots view_slots = {owned_view, 0, d->buffer_view_count};
    for (uint32_t i = 0; i < d->accessor_count; i++)
        if (job->acc_state[i] == GA__OPT_OWNED) owned_acc[acc_slots.owned_count++] = i;
    for (uint32_t i = 0; i < d->buffer_view_count; i++)
        if (job->view_state[i] == GA__OPT_OWNED) owned_view[view_slots.owned_count++] = i;

    /* 4. the animations */
    ga__sb anims = {0};
    anims.allocator = al;
    ga__sb_str(&anims, "[");
    for (uint32_t a = 0; a < d->animation_count && r == GA_SUCCESS; a++) {
        if (a) ga__sb_str(&anims, ",");
        uint32_t tok = a < job->animation_tokens_n ? job->animation_tokens[a] : 0;
        if (!job->optimized[a] || !tok) {
            if (tok) ga__sb_token(&anims, j, tok);
            continue;
        }
        const ga__opt_clip* clip = &job->clips[a];
        ga__free(al, input_of);
        ga__free(al, output_of);
        input_of = (uint32_t*)ga__alloc_array(al, clip->track_count + 1, sizeof(uint32_t));
        output_of = (uint32_t*)ga__alloc_array(al, clip->track_count + 1, sizeof(uint32_t));
        if (!input_of || !output_of ||
            !ga__opt_emit_clip(job, &out, a, bin, bin_buffer, fallback_buffer, &acc_slots, &view_slots, input_of,
                               output_of)) {
            r = GA_ERROR_OUT_OF_MEMORY;
            break;
        }
        uint32_t n_channels = 0;
        uint32_t* channel_tokens = ga__opt_elements(al, j, ga__opt_member(j, tok, "channels"), &n_channels);
        ga__sb channels = {0}, samplers = {0};
        channels.allocator = samplers.allocator = al;
        ga__sb_str(&channels, "[");
        ga__sb_str(&samplers, "[");
        for (uint32_t i = 0; i < clip->track_count; i++) {
            const ga__opt_track* t = &clip->tracks[i];
            if (i) {
                ga__sb_str(&channels, ",");
                ga__sb_str(&samplers, ",");
            }
            char index[16];
            snprintf(index, sizeof index, "%u", i);
            ga__opt_patch patch = {"sampler", index};
            if (channel_tokens && t->channel < n_channels)
                ga__sb_object(&channels, j, channel_tokens[t->channel], &patch, 1);
            ga__sb_fmt(&samplers, "{\"input\":%u,\"output\":%u,\"interpolation\":\"%s\"}", input_of[i], output_of[i],
                       ga_interpolation_name(t->interpolation));
        }
        ga__sb_str(&channels, "]");
        ga__sb_str(&samplers, "]");
        ga__free(al, channel_tokens);
        ga__opt_patch patches[2] = {{"channels", channels.data}, {"samplers", samplers.data}};
        if (channels.failed || samplers.failed) r = GA_ERROR_OUT_OF_MEMORY;
        else ga__sb_object(&anims, j, tok, patches, 2);
        ga__sb_free(&channels);
        ga__sb_free(&samplers);
    }
    ga__sb_str(&anims, "]");
    if (r != GA_SUCCESS || anims.failed) {
        ga__sb_free(&anims);
        r = r != GA_SUCCESS ? r : GA_ERROR_OUT_OF_MEMORY;
        goto done;
    }
    if (job->t_animations)
        splices[splice_count++] = (ga__opt_splice){job->t_animations, "animations", ga__sb_take(&anims)};
    else ga__sb_free(&anims);

    /* 5. accessors: kept entries as they are, owned slots with new data or placeholders */
    {
        uint32_t length = ga__opt_array_length(job->acc_state, d->accessor_count, &acc_slots, out.accessor_count);
        ga__sb sb = {0};
        sb.allocator = al;
        ga__sb_str(&sb, "[");
        for (uint32_t i = 0; i < length; i++) {
            if (i) ga__sb_str(&sb, ",");
            const char* text = ga__opt_slot_text(&acc_slots, out.accessor_json, out.accessor_count, i);
            if (text) ga__sb_str(&sb, text);
            else if (i < d->accessor_count && job->acc_state[i] == GA__OPT_KEEP)
                ga__sb_token(&sb, j, job->accessor_tokens[i]);
            else ga__sb_str(&sb, "{\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}");
        }
        ga__sb_str(&sb, "]");
        if (sb.failed) r = GA_ERROR_OUT_OF_MEMORY;
        splices[splice_count++] = (ga__opt_splice){job->t_accessors, "accessors", ga__sb_take(&sb)};
    }
    /* 6. bufferViews */
    {
        uint32_t length = ga__opt_array_length(job->view_state, d->buffer_view_count, &view_slots, out.view_count);
        ga__sb sb = {0};
        sb.allocator = al;
        ga__sb_str(&sb, "[");
        for (uint32_t i = 0; i < length; i++) {
            if (i) ga__sb_str(&sb, ",");
            const char* text = ga__opt_slot_text(&view_slots, out.view_json, out.view_count, i);
            if (text) {
                ga__sb_str(&sb, text);
                continue;
            }
            if (!(i < d->buffer_view_count && job->view_state[i] == GA__OPT_KEEP)) {
                ga__sb_fmt(&sb, "{\"buffer\":%u,\"byteLength\":1}", bin_buffer);
                continue;
            }
            const ga_buffer_view* bv = &d->buffer_views[i];
            uint32_t vt = job->view_tokens[i];
            char offset[32], ext_offset[32];
            uint64_t mapped = ga__opt_map(job, bv->buffer, bv->byte_offset);
            snprintf(offset, sizeof offset, "%llu", (unsigned long long)mapped);
            ga__opt_patch patches[2] = {{"byteOffset", NULL}, {"extensions", NULL}};
            size_t patch_count = 0;
            if (mapped != bv->byte_offset) patches[patch_count++] = (ga__opt_patch){"byteOffset", offset};
            uint32_t ext = ga__opt_meshopt_ext(j, vt);
            ga__sb ext_sb = {0}, exts_sb = {0};
            ext_sb.allocator = exts_sb.allocator = al;
            if (ext) {
                int64_t eb = ga__opt_int_or(j, ga__opt_member(j, ext, "buffer"), -1);
                uint64_t eo = (uint64_t)ga__opt_int_or(j, ga__opt_member(j, ext, "byteOffset"), 0);
                uint64_t em = ga__opt_map(job, eb, eo);
                if (em != eo) {
                    snprintf(ext_offset, sizeof ext_offset, "%llu", (unsigned long long)em);
                    ga__opt_patch ep = {"byteOffset", ext_offset};
                    ga__sb_object(&ext_sb, j, ext, &ep, 1);
                    uint32_t exts = ga__opt_member(j, vt, "extensions");
                    bool khr = !ga__opt_member(j, exts, "EXT_meshopt_compression");
                    ga__opt_patch xp = {khr ? "KHR_meshopt_compression" : "EXT_meshopt_compression", ext_sb.data};
                    ga__sb_object(&exts_sb, j, exts, &xp, 1);
                    if (!exts_sb.failed && !ext_sb.failed)
                        patches[patch_count++] = (ga__opt_patch){"extensions", exts_sb.data};
                }
            }
            ga__sb_object(&sb, j, vt, patches, patch_count);
            ga__sb_free(&ext_sb);
            ga__sb_free(&exts_sb);
        }
        ga__sb_str(&sb, "]");
        if (sb.failed) r = GA_ERROR_OUT_OF_MEMORY;
        splices[splice_count++] = (ga__opt_splice){job->t_views, "bufferViews", ga__sb_take(&sb)};
    }
    /* 7. buffers and external files */
    {
        const char* bin_name = o->bin_name && *o->bin_name ? o->bin_name : "optimized.bin";
        ga__sb sb = {0};
        sb.allocator = al;
        res->files = (ga_optimize_file*)ga__calloc_array(al, buffer_total + 1, sizeof(ga_optimize_file));
        if (!res->files) r = GA_ERROR_OUT_OF_MEMORY;
        ga__sb_str(&sb, "[");
        if (meshopt && out.meshopt_views == 0) buffer_total--; /* the fallback buffer is last: drop it */
        for (uint32_t b = 0; b < buffer_total && r == GA_SUCCESS; b++) {
            if (b) ga__sb_str(&sb, ",");
            if (meshopt && b == fallback_buffer) {
                ga__sb_fmt(&sb,
                           "{\"byteLength\":%llu,\"extensions\":{\"EXT_meshopt_compression\":{\"fallback\":true}}}",
                           (unsigned long long)(out.fallback_bytes ? out.fallback_bytes : 4));
                continue;
            }
            const ga__sb* bytes = b == bin_buffer && new_bin ? &new_bin_bytes : &job->buffers[b].bytes;
            bool loaded = (b == bin_buffer && new_bin) || d->buffers[b].data;
            if (!loaded) {
                ga__sb_token(&sb, j, job->buffer_tokens[b]);
                continue;
            }
            bool is_bin = job->is_glb && b == 0 && (new_bin || d->buffers[0].uri.length == 0);
            bool data_uri =
                !new_bin && d->buffers[b].uri.length >= 5 && memcmp(d->buffers[b].uri.data, "data:", 5) == 0;
            if (new_bin && b == bin_buffer) data_uri = false;
            char length[32];
            snprintf(length, sizeof length, "%llu", (unsigned long long)(bytes->size ? bytes->size : 1));
            ga__sb uri = {0};
            uri.allocator = al;
            if (data_uri) {
                ga__sb_str(&uri, "\"data:application/octet-stream;base64,");
                ga__sb_base64(&uri, (const uint8_t*)bytes->data, bytes->size);
                ga__sb_str(&uri, "\"");
            } else if (!is_bin) {
                char* name = ga__opt_file_name(al, bin_name, res->file_count);
                uint8_t* copy = (uint8_t*)ga__alloc(al, bytes->size + 1);
                if (!name || !copy) {
                    ga__free(al, name);
                    ga__free(al, copy);
                    r = GA_ERROR_OUT_OF_MEMORY;
                    break;
                }
                if (bytes->size) memcpy(copy, bytes->data, bytes->size);
                res->files[res->file_count].uri = name;
                res->files[res->file_count].data = copy;
                res->files[res->file_count].size = bytes->size;
                res->file_count++;
                ga__opt_uri_json(&uri, name);
            }
            if (b < job->buffer_count) {
                ga__opt_patch patches[2] = {{"byteLength", length}, {"uri", is_bin ? NULL : uri.data}};
                ga__sb_object(&sb, j, job->buffer_tokens[b], patches, 2);
            } else {
                ga__sb_fmt(&sb, "{\"byteLength\":%s", length);
                if (!is_bin) ga__sb_fmt(&sb, ",\"uri\":%s", uri.data);
                ga__sb_str(&sb, "}");
            }
            if (uri.failed) r = GA_ERROR_OUT_OF_MEMORY;
            ga__sb_free(&uri);
        }
        ga__sb_str(&sb, "]");
        if (sb.failed) r = GA_ERROR_OUT_OF_MEMORY;
        splices[splice_count++] = (ga__opt_splice){job->t_buffers, "buffers", ga__sb_take(&sb)};
    }
    /* 8. extensions lists */
    if (meshopt && out.meshopt_views) {
        const char* name = "\"EXT_meshopt_compression\"";
        uint32_t lists[2] = {job->t_used, job->t_required};
        const char* keys[2] = {"extensionsUsed", "extensionsRequired"};
        for (int l = 0; l < 2; l++) {
            ga__sb sb = {0};
            sb.allocator = al;
            uint32_t t = lists[l];
            bool present = false;
            if (t && j->tokens[t].type == GA_JSON_ARRAY) {
                uint32_t k = t + 1;
                for (uint32_t m = 0; m < j->tokens[t].size; m++, k = j->tokens[k].next)
                    if (ga__json_equals(j, k, "EXT_meshopt_compression")) present = true;
                if (present) { continue; }
                ga__sb_put(&sb, j->text + j->tokens[t].start, j->tokens[t].end - 1 - j->tokens[t].start);
                if (j->tokens[t].size) ga__sb_str(&sb, ",");
                ga__sb_str(&sb, name);
                ga__sb_str(&sb, "]");
            } else {
                ga__sb_fmt(&sb, "[%s]", name);
            }
            if (sb.failed) r = GA_ERROR_OUT_OF_MEMORY;
            splices[splice_count++] = (ga__opt_splice){t, keys[l], ga__sb_take(&sb)};
        }
    }
    if (r != GA_SUCCESS) goto done;
    /* 9. the JSON text: the original with the splices */
    {
        ga__sb text = {0};
        text.allocator = al;
        size_t at = 0;
        /* replaced values in text order */
        for (;;) {
            int next = -1;
            for (uint32_t s = 0; s < splice_count; s++)
                if (splices[s].token && j->tokens[splices[s].token].start >= at &&
                    (next < 0 || j->tokens[splices[s].token].start < j->tokens[splices[next].token].start))
                    next = (int)s;
            if (next < 0) break;
            size_t s0, s1;
            ga__opt_span(j, splices[next].token, &s0, &s1);
            ga__sb_put(&text, j->text + at, s0 - at);
            ga__sb_str(&text, splices[next].text ? splices[next].text : "[]");
            at = s1;
        }
        size_t close = j->tokens[0].end - 1;
        ga__sb_put(&text, j->text + at, close - at);
        bool empty = j->tokens[0].size == 0;
        for (uint32_t s = 0; s < splice_count; s++) {
            if (splices[s].token) continue;
            if (!empty) ga__sb_str(&text, ",");
            empty = false;
            ga__sb_fmt(&text, "\"%s\":%s", splices[s].key, splices[s].text ? splices[s].text : "[]");
        }
        ga__sb_put(&text, j->text + close, j->size - close);
        if (text.failed) {
            ga__sb_free(&text);
            r = GA_ERROR_OUT_OF_MEMORY;
            goto done;
        }
        if (!job->is_glb) {
            res->file = text;
        } else {
            /* GLB: header, JSON chunk (spaces), BIN chunk (zeros) when buffer 0 is the BIN */
            const ga__sb* binb = NULL;
            if (buffer_total > 0 && ((new_bin && bin_buffer == 0) ||
                                     (job->buffer_count && d->buffers[0].data && d->buffers[0].uri.length == 0)))
                binb = bin_buffer == 0 && new_bin ? &new_bin_bytes : &job->buffers[0].bytes;
            ga__sb_pad(&text, 4, ' ');
            uint64_t bin_len = binb ? (binb->size + 3) / 4 * 4 : 0;
            if (bin_len == 0 && binb) bin_len = 4;
            uint64_t total = 12 + 8 + text.size + (binb ? 8 + bin_len : 0);
            if (total > UINT32_MAX) {
                ga__sb_free(&text);
                r = GA_ERROR_LIMIT_EXCEEDED;
                goto done;
            }
            uint32_t header[5] = {0x46546C67u, 2, (uint32_t)total, (uint32_t)text.size, 0x4E4F534Au};
            ga__sb_put(&res->file, header, sizeof header);
            ga__sb_put(&res->file, text.data, text.size);
            if (binb) {
                uint32_t chunk[2] = {(uint32_t)bin_len, 0x004E4942u};
                ga__sb_put(&res->file, chunk, sizeof chunk);
                ga__sb_put(&res->file, binb->data, binb->size);
                static const char zeros[4] = {0};
                ga__sb_put(&res->file, zeros, (size_t)(bin_len - binb->size));
            }
            ga__sb_free(&text);
            if (res->file.failed) r = GA_ERROR_OUT_OF_MEMORY;
        }
    }
    /* bytes per clip */
    for (uint32_t a = 0; a < d->animation_count; a++) {
        if (!job->optimized[a]) continue;
        for (uint32_t v = 0; v < out.clip_view_count[a]; v++)
            res->clip_bytes_after[a] += out.view_bytes[out.clip_first_view[a] + v];
    }
    for (uint32_t v = 0; v < out.view_count; v++) res->bytes_after += out.view_bytes[v];
done:
    for (uint32_t s = 0; s < splice_count; s++) ga__free(al, splices[s].text);
    for (uint32_t i = 0; i < out.accessor_count; i++) ga__free(al, out.accessor_json[i]);
    for (uint32_t i = 0; i < out.view_count; i++) ga__free(al, out.view_json[i]);
    ga__free(al, out.accessor_json);
    ga__free(al, out.view_json);
    ga__free(al, out.view_bytes);
    ga__free(al, out.clip_first_view);
    ga__free(al, out.clip_view_count);
    ga__free(al, owned_acc);
    ga__free(al, owned_view);
    ga__free(al, input_of);
    ga__free(al, output_of);
    ga__sb_free(&new_bin_bytes);
    if (r != GA_SUCCESS) ga__opt_result_free(al, res);
    return r;
}

/* ---- the public call ----------------------------------------------------------------------------- */

/* Bytes of the views animation `a` of `d` uses (json: its text, for meshopt lengths); marks them in
 * `seen` (may be NULL). */
static uint64_t ga__opt_clip_bytes(const ga_document* d, const ga_json* j, const uint32_t* view_tokens, uint32_t a,
                                   uint8_t* seen, uint8_t* local) {
    uint64_t bytes = 0;
    memset(local, 0, d->buffer_view_count + 1);
    const ga_animation* an = &d->animations[a];
    for (uint32_t s = 0; s < an->sampler_count; s++) {
        int32_t acc[2] = {an->samplers[s].input, an->samplers[s].output};
        for (int k = 0; k < 2; k++) {
            if (acc[k] < 0 || (uint32_t)acc[k] >= d->accessor_count) continue;
            int32_t v = d->accessors[acc[k]].buffer_view;
            if (v < 0 || (uint32_t)v >= d->buffer_view_count || local[v]) continue;
            local[v] = 1;
            if (seen) seen[v] = 1;
            uint32_t ext = view_tokens ? ga__opt_meshopt_ext(j, view_tokens[v]) : 0;
            bytes += ext ? (uint64_t)ga__opt_int_or(j, ga__opt_member(j, ext, "byteLength"), 0)
                         : d->buffer_views[v].byte_length;
        }
    }
    return bytes;
}

typedef struct ga__opt_forward {
    ga__opt_error_list* list;
    ga_diagnostic_fn fn;
    void* user;
} ga__opt_forward;
static void ga__opt_forward_diag(void* user, const ga_diagnostic* d) {
    ga__opt_forward* f = (ga__opt_forward*)user;
    ga__opt_collect_error(f->list, d);
    if (f->fn && ga_diagnostic_blocks_loading(d)) f->fn(f->user, d);
}

void ga_optimize_output_free(ga_optimize_output* output) {
    if (!output) return;
    ga__opt_owner* owner = (ga__opt_owner*)output;
    ga_allocator al = output->allocator;
    ga__free(&al, (void*)output->data);
    for (uint32_t i = 0; i < output->file_count; i++) {
        ga__free(&al, (void*)owner->files[i].uri);
        ga__free(&al, (void*)owner->files[i].data);
    }
    ga__free(&al, owner->files);
    for (uint32_t i = 0; i < output->clip_count; i++) ga__free(&al, owner->names[i]);
    ga__free(&al, owner->names);
    ga__free(&al, owner->clips);
    ga__free(&al, owner);
}

static void ga__opt_job_free(ga__opt_job* job) {
    const ga_allocator* al = &job->allocator;
    for (uint32_t a = 0; job->clips && job->doc && a < job->doc->animation_count; a++)
        ga__opt_clip_free(al, &job->clips[a]);
    ga__free(al, job->clips);
    ga__free(al, job->optimized);
    for (uint32_t b = 0; job->buffers && b < job->buffer_count; b++) {
        ga__sb_free(&job->buffers[b].bytes);
        ga__free(al, job->buffers[b].ranges);
    }
    ga__free(al, job->buffers);
    ga__free(al, job->acc_state);
    ga__free(al, job->view_state);
    ga__free(al, job->accessor_tokens);
    ga__free(al, job->view_tokens);
    ga__free(al, job->buffer_tokens);
    ga__free(al, job->animation_tokens);
    ga__json_free(&job->json, al);
}

ga_result ga_optimize(const ga_optimize_options* options, const void* data, size_t size, const char* base_dir,
                      ga_optimize_output** out) {
    if (out) *out = NULL;
    ga_optimize_options defaults;
    memset(&defaults, 0, sizeof defaults);
    const ga_optimize_options* o = options ? options : &defaults;
    ga__opt_job job;
    memset(&job, 0, sizeof job);
    job.options = o;
    job.allocator = ga__allocator_or_default(&o->allocator);
    ga__sink_init(&job.sink, o->diagnostic, o->diagnostic_user, 0);
    const ga_allocator* al = &job.allocator;
    if (!out || !data || size == 0)
        return ga__opt_fail(&job, GA_ERROR_INVALID_ARGUMENT, "OPTIMIZE_OPTIONS", "no input or no output pointer");
    if (!(o->max_error >= 1e-9 && o->max_error <= 1e3))
        return ga__opt_fail(&job, GA_ERROR_INVALID_ARGUMENT, "OPTIMIZE_OPTIONS",
                            "max_error must be a finite number of metres in [1e-9, 1000]");
    if (!(o->shell == 0 || (o->shell > 0 && o->shell <= 1e3)))
        return ga__opt_fail(&job, GA_ERROR_INVALID_ARGUMENT, "OPTIMIZE_OPTIONS",
                            "shell must be a finite number of metres in (0, 1000] (0 = default 0.03)");
    if (!(o->resample == 0 || (o->resample >= 1 && o->resample <= 1e4)))
        return ga__opt_fail(&job, GA_ERROR_INVALID_ARGUMENT, "OPTIMIZE_OPTIONS",
                            "resample must be 0 (off) or a finite rate in Hz in [1, 10000]");
    if (o->meshopt && !ga__meshopt_supported())
        return ga__opt_fail(&job, GA_ERROR_UNSUPPORTED, "OPTIMIZE_OPTIONS", "built without libmeshoptimizer");
    if (o->bin_name && (strchr(o->bin_name, '/') || strchr(o->bin_name, '\\') || strchr(o->bin_name, '"')))
        return ga__opt_fail(&job, GA_ERROR_INVALID_ARGUMENT, "OPTIMIZE_OPTIONS", "bin_name must be a plain file name");
    job.max_error = o->max_error;
    job.shell = o->shell > 0 ? o->shell : 0.03;

    ga__opt_error_list input_errors = {0}, output_errors = {0};
    input_errors.allocator = output_errors.allocator = al;
    ga__opt_forward forward = {&input_errors, o->diagnostic, o->diagnostic_user};
    ga_load_options lo;
    memset(&lo, 0, sizeof lo);
    lo.allocator = job.allocator;
    lo.diagnostic = ga__opt_forward_diag;
    lo.diagnostic_user = &forward;
    ga_document* doc = NULL;
    ga_document* result_doc = NULL;
    ga_rig* rig = NULL;
    ga__opt_owner* owner = NULL;
    ga__opt_result res;
    memset(&res, 0, sizeof res);
    uint8_t *seen = NULL, *local = NULL;
    ga_result r = ga_load_memory(&lo, data, size, base_dir, &doc);
    if (r != GA_SUCCESS) goto done;
    job.doc = doc;
    job.is_glb = ga__is_glb(data, size);
    const char* text = (const char*)data;
    size_t text_size = size;
    if (job.is_glb) {
        ga_glb_view glb;
        ga_diag_sink quiet;
        ga__sink_init(&quiet, NULL, NULL, 0);
        r = ga__glb_parse((const uint8_t*)data, size, &quiet, &glb);
        if (r != GA_SUCCESS) goto done;
        text = (const char*)glb.json;
        text_size = glb.json_size;
    }
    {
        ga_diag_sink quiet;
        ga__sink_init(&quiet, NULL, NULL, 0);
        r = ga__json_parse(text, text_size, al, NULL, &quiet, &job.json);
        if (r != GA_SUCCESS) goto done;
    }
    if (job.json.count == 0 || job.json.tokens[0].type != GA_JSON_OBJECT) {
        r = ga__opt_fail(&job, GA_ERROR_INVALID_GLTF, "OPTIMIZE_INPUT", "the JSON is not an object");
        goto done;
    }
    job.t_animations = ga__opt_member(&job.json, 0, "animations");
    job.t_accessors = ga__opt_member(&job.json, 0, "accessors");
    job.t_views = ga__opt_member(&job.json, 0, "bufferViews");
    job.t_buffers = ga__opt_member(&job.json, 0, "buffers");
    job.t_used = ga__opt_member(&job.json, 0, "extensionsUsed");
    job.t_required = ga__opt_member(&job.json, 0, "extensionsRequired");
    job.accessor_tokens = ga__opt_elements(al, &job.json, job.t_accessors, &job.accessor_tokens_n);
    job.view_tokens = ga__opt_elements(al, &job.json, job.t_views, &job.view_tokens_n);
    job.buffer_tokens = ga__opt_elements(al, &job.json, job.t_buffers, &job.buffer_tokens_n);
    job.animation_tokens = ga__opt_elements(al, &job.json, job.t_animations, &job.animation_tokens_n);
    job.buffer_count = doc->buffer_count;
    job.clips = (ga__opt_clip*)ga__calloc_array(al, doc->animation_count + 1, sizeof(ga__opt_clip));
    job.optimized = (uint8_t*)ga__calloc_array(al, doc->animation_count + 1, 1);
    job.buffers = (ga__opt_buffer*)ga__calloc_array(al, doc->buffer_count + 1, sizeof(ga__opt_buffer));
    seen = (uint8_t*)ga__calloc_array(al, doc->buffer_view_count + 1, 1);
    local = (uint8_t*)ga__calloc_array(al, doc->buffer_view_count + 1, 1);
    if (!job.clips || !job.optimized || !job.buffers || !seen || !local ||
        job.accessor_tokens_n != doc->accessor_count || job.view_tokens_n != doc->buffer_view_count ||
        job.buffer_tokens_n != doc->buffer_count || job.animation_tokens_n != doc->animation_count) {
        r = GA_ERROR_OUT_OF_MEMORY;
        goto done;
    }
    {
        ga_runtime_options ro;
        memset(&ro, 0, sizeof ro);
        ro.allocator = job.allocator;
        r = ga_rig_create(doc, &ro, &rig);
        if (r != GA_SUCCESS) goto done;
    }
    owner = (ga__opt_owner*)ga__calloc_array(al, 1, sizeof *owner);
    if (owner) {
        owner->clips = (ga_optimize_clip*)ga__calloc_array(al, doc->animation_count + 1, sizeof(ga_optimize_clip));
        owner->names = (char**)ga__calloc_array(al, doc->animation_count + 1, sizeof(char*));
    }
    if (!owner || !owner->clips || !owner->names) {
        r = GA_ERROR_OUT_OF_MEMORY;
        goto done;
    }
    owner->out.allocator = job.allocator;
    /* attempts with tighter tolerances if the written file should miss the bound */
    double tighten = 1.0;
    for (int attempt = 0;; attempt++, tighten *= 0.25) {
        ga__opt_result_free(al, &res);
        ga_document_free(result_doc);
        result_doc = NULL;
        ga__opt_errors_free(&output_errors);
        output_errors.allocator = al;
        r = ga__opt_attempt(&job, tighten, rig, &res);
        if (r != GA_SUCCESS) goto done;
        ga__opt_files files = {res.files, res.file_count};
        ga_load_options vo;
        memset(&vo, 0, sizeof vo);
        vo.allocator = job.allocator;
        vo.diagnostic = ga__opt_collect_error;
        vo.diagnostic_user = &output_errors;
        vo.read_file = ga__opt_read_file;
        vo.read_file_user = &files;
        r = ga_load_memory(&vo, res.file.data, res.file.size, "", &result_doc);
        /* errors the input did not have */
        const char* new_error = NULL;
        for (uint32_t i = 0; i < output_errors.count && !new_error; i++) {
            bool found = false;
            for (uint32_t k = 0; k < input_errors.count && !found; k++)
                found = strcmp(output_errors.items[i], input_errors.items[k]) == 0;
            if (!found) new_error = output_errors.items[i];
        }
        if (r != GA_SUCCESS || new_error || output_errors.failed || input_errors.failed) {
            char message[700];
            snprintf(message, sizeof message, "the output does not load as a valid file (%s); nothing written",
                     new_error ? new_error : ga_result_string(r));
            r = ga__opt_fail(&job, GA_ERROR_INVALID_GLTF, "OPTIMIZE_CHECK_FAILED", message);
            goto done;
        }
        double worst = 0, worst_weights = 0;
        for (uint32_t a = 0; a < doc->animation_count; a++) {
            ga_optimize_clip* c = &owner->clips[a];
            c->max_error = c->max_weight_error = 0;
            if (!job.optimized[a]) continue;
            r = ga__optimize_measure(doc, a, result_doc, a, job.shell, al, &c->max_error, &c->max_weight_error);
            if (r != GA_SUCCESS) goto done;
            worst = fmax(worst, c->max_error);
            worst_weights = fmax(worst_weights, c->max_weight_error);
        }
        if (worst <= job.max_error && worst_weights <= job.max_error) {
            owner->out.max_error = worst;
            owner->out.max_weight_error = worst_weights;
            break;
        }
        if (attempt == 3) {
            char message[256];
            snprintf(message, sizeof message,
                     "the output misses the bound (%.9g m, weights %.9g > %.9g); nothing written", worst, worst_weights,
                     job.max_error);
            r = ga__opt_fail(&job, GA_ERROR_INVALID_GLTF, "OPTIMIZE_CHECK_FAILED", message);
            goto done;
        }
    }
    /* the report */
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        ga_optimize_clip* c = &owner->clips[a];
        const ga_animation* an = &doc->animations[a];
        owner->names[a] = ga__opt_strdup(al, an->name.data ? an->name.data : "");
        if (!owner->names[a]) {
            r = GA_ERROR_OUT_OF_MEMORY;
            goto done;
        }
        c->name.data = owner->names[a];
        c->name.length = an->name.length;
        c->optimized = job.optimized[a];
        c->channels_before = an->channel_count;
        for (uint32_t s = 0; s < an->sampler_count; s++) {
            int32_t input = an->samplers[s].input;
            if (input >= 0 && (uint32_t)input < doc->accessor_count) c->keys_before += doc->accessors[input].count;
        }
        c->bytes_before = ga__opt_clip_bytes(doc, &job.json, job.view_tokens, a, seen, local);
        if (job.optimized[a]) {
            c->channels_after = job.clips[a].track_count;
            for (uint32_t t = 0; t < job.clips[a].track_count; t++) c->keys_after += job.clips[a].tracks[t].key_count;
            c->bytes_after = res.clip_bytes_after[a];
        } else {
            c->channels_after = c->channels_before;
            c->keys_after = c->keys_before;
            c->bytes_after = c->bytes_before;
        }
    }
    for (uint32_t v = 0; v < doc->buffer_view_count; v++) {
        if (!seen[v]) continue;
        uint32_t ext = ga__opt_meshopt_ext(&job.json, job.view_tokens[v]);
        owner->out.bytes_before +=
            ext ? (uint64_t)ga__opt_int_or(&job.json, ga__opt_member(&job.json, ext, "byteLength"), 0)
                : doc->buffer_views[v].byte_length;
    }
    /* verbatim clips keep their views: count each once */
    memset(seen, 0, doc->buffer_view_count + 1);
    owner->out.bytes_after = res.bytes_after;
    for (uint32_t a = 0; a < doc->animation_count; a++)
        if (!job.optimized[a]) ga__opt_clip_bytes(doc, &job.json, job.view_tokens, a, seen, local);
    for (uint32_t v = 0; v < doc->buffer_view_count; v++)
        if (seen[v]) owner->out.bytes_after += doc->buffer_views[v].byte_length;
    owner->out.size = res.file.size;
    owner->out.data = (const uint8_t*)ga__sb_take(&res.file);
    owner->out.is_glb = job.is_glb;
    owner->out.file_count = res.file_count;
    owner->out.files = owner->files = res.files;
    res.files = NULL;
    res.file_count = 0;
    owner->out.clip_count = doc->animation_count;
    owner->out.clips = owner->clips;
    if (!owner->out.data) r = GA_ERROR_OUT_OF_MEMORY;
done:
    if (r != GA_SUCCESS && owner) {
        owner->out.clip_count = doc ? doc->animation_count : 0;
        ga_optimize_output_free(&owner->out);
        owner = NULL;
    }
    if (owner) *out = &owner->out;
    ga__opt_result_free(al, &res);
    ga__free(al, seen);
    ga__free(al, local);
    ga__opt_errors_free(&input_errors);
    ga__opt_errors_free(&output_errors);
    ga__opt_job_free(&job);
    ga_rig_free(rig);
    ga_document_free(result_doc);
    ga_document_free(doc);
    return r;
}
