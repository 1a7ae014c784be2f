/* The loader: container -> JSON -> document -> buffers -> views -> hierarchy -> checks.
 * Every step reports what is wrong; the load fails if an error blocks loading (the policy table in
 * diag.c: what cannot be read unambiguously or safely), other errors are only reported. A failed
 * load frees everything it allocated. */
#include "io/parse.h"

#include <stdio.h>
#include <stdlib.h>

enum {
    GA_DEFAULT_MAX_JSON_BYTES = 256u << 20,
    GA_DEFAULT_MAX_NODES = 1u << 24,
    GA_DEFAULT_MAX_ELEMENTS = 1u << 26
};
#define GA_DEFAULT_MAX_BUFFER_BYTES ((uint64_t)4 << 30)

typedef struct loader {
    ga_load_options options;
    ga_limits limits;
    ga_allocator allocator;
    ga_diag_sink sink;
    ga_document_impl* impl;
    ga_parsed parsed;
    const char* base_dir;          /* NULL when unknown */
    ga_glb_view glb;
    bool is_glb;
    ga_result result;              /* the first failure */
    ga_result deferred;            /* first INVALID_GLTF/INVALID_DATA of a stage: the result if an error blocks */
    uint64_t buffer_bytes;         /* total resolved external + data URI bytes */
    uint32_t blocking_validation_errors;  /* ga_validate errors that fail the load */
    uint64_t validation_delivered;        /* ga_validate diagnostics passed to the caller */
} loader;

static void ga__fail_with(loader* l, ga_result result) {
    if (l->result == GA_SUCCESS) l->result = result;
}

static uint32_t ga__blocking_errors(const loader* l) { return l->sink.blocking_errors + l->blocking_validation_errors; }

/* A stage's result: a failure caused by reported errors counts only if one of them blocks loading
 * (the stage's result becomes the load's result at the end); any other failure (memory, limits,
 * I/O, unsupported) fails the load. `blocking_before`: blocking_errors() when the stage began. */
static void ga__stage_result(loader* l, ga_result result, uint32_t blocking_before) {
    if (result == GA_ERROR_INVALID_GLTF || result == GA_ERROR_INVALID_DATA) {
        if (l->deferred == GA_SUCCESS && ga__blocking_errors(l) > blocking_before) l->deferred = result;
    } else if (result != GA_SUCCESS) {
        ga__fail_with(l, result);
    }
}

static ga_limits ga__limits_with_defaults(const ga_limits* in) {
    ga_limits l = in ? *in : (ga_limits){0};
    if (!l.max_json_bytes) l.max_json_bytes = GA_DEFAULT_MAX_JSON_BYTES;
    if (!l.max_json_depth) l.max_json_depth = 512;
    if (!l.max_nodes) l.max_nodes = GA_DEFAULT_MAX_NODES;
    if (!l.max_elements) l.max_elements = GA_DEFAULT_MAX_ELEMENTS;
    if (!l.max_buffer_bytes) l.max_buffer_bytes = GA_DEFAULT_MAX_BUFFER_BYTES;
    if (!l.max_diagnostics) l.max_diagnostics = 1000;
    if (!l.max_memory_ratio) l.max_memory_ratio = 8;
    return l;
}

/* Keeps a heap block alive until ga_document_free. */
static bool ga__own_block(loader* l, void* block) {
    ga_document_impl* impl = l->impl;
    if (impl->owned_block_count == impl->owned_block_capacity) {
        uint32_t capacity = impl->owned_block_capacity ? impl->owned_block_capacity * 2 : 8;
        void** grown = (void**)ga__alloc_array(&l->allocator, capacity, sizeof(void*));
        if (!grown) return false;
        if (impl->owned_block_count) memcpy(grown, impl->owned_blocks, impl->owned_block_count * sizeof(void*));
        ga__free(&l->allocator, impl->owned_blocks);
        impl->owned_blocks = grown;
        impl->owned_block_capacity = capacity;
    }
    impl->owned_blocks[impl->owned_block_count++] = block;
    return true;
}

static void ga__buffer_pointer(char* out, size_t size, uint32_t index, const char* leaf) {
    if (leaf) snprintf(out, size, "/buffers/%u/%s", index, leaf);
    else snprintf(out, size, "/buffers/%u", index);
}

/* ---- buffers -------------------------------------------------------------------------------- */

static bool ga__charge_buffer_bytes(loader* l, uint32_t index, uint64_t bytes) {
    if (!ga__add_u64(l->buffer_bytes, bytes, &l->buffer_bytes) || l->buffer_bytes > l->limits.max_buffer_bytes) {
        char pointer[64];
        ga__buffer_pointer(pointer, sizeof pointer, index, NULL);
        ga__report(&l->sink, GA_SEVERITY_ERROR, "LIMIT_BUFFER_BYTES", pointer,
                   "Buffers exceed the limit of %llu bytes.", (unsigned long long)l->limits.max_buffer_bytes);
        ga__fail_with(l, GA_ERROR_LIMIT_EXCEEDED);
        return false;
    }
    return true;
}

/* Checks the resolved size against byteLength; only buffers holding all declared bytes get data. */
static void ga__set_buffer_data(loader* l, uint32_t index, ga_buffer* buffer, const uint8_t* data, uint64_t size) {
    char pointer[64];
    ga__buffer_pointer(pointer, sizeof pointer, index, NULL);
    if (size < buffer->byte_length) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "BUFFER_BYTE_LENGTH_MISMATCH", pointer,
                   "Actual data byte length (%llu) is less than the declared buffer byte length (%llu).",
                   (unsigned long long)size, (unsigned long long)buffer->byte_length);
        ga__fail_with(l, GA_ERROR_INVALID_DATA);
        return;
    }
    buffer->data = data;
}

static void ga__load_data_uri(loader* l, uint32_t index, ga_buffer* buffer) {
    char pointer[64];
    ga__buffer_pointer(pointer, sizeof pointer, index, "uri");
    /* The payload is read in place from the JSON text when the parser left it there. */
    const ga_string* uri = l->parsed.data_uris[index].data ? &l->parsed.data_uris[index] : &buffer->uri;
    const char *media, *payload;
    size_t media_length, payload_length;
    bool is_base64;
    if (l->is_glb) {
        ga__report(&l->sink, GA_SEVERITY_INFO, "URI_GLB", pointer, "URI is used in GLB container.");
        ga__report(&l->sink, GA_SEVERITY_WARNING, "DATA_URI_GLB", pointer, "Data URI is used in GLB container.");
    }
    if (!ga__data_uri_split(uri->data, uri->length, &media, &media_length, &is_base64, &payload, &payload_length)) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "INVALID_URI", pointer, "Invalid URI: malformed data URI.");
        ga__fail_with(l, GA_ERROR_INVALID_GLTF);
        return;
    }
    bool octet = media_length == 24 && memcmp(media, "application/octet-stream", 24) == 0;
    bool gltf_buffer = media_length == 23 && memcmp(media, "application/gltf-buffer", 23) == 0;
    if (!octet && !gltf_buffer) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "BUFFER_DATA_URI_MIME_TYPE_INVALID", pointer,
                   "Data URI media type must be 'application/octet-stream' or 'application/gltf-buffer'. Found '%.*s' instead.",
                   (int)media_length, media);
        ga__fail_with(l, GA_ERROR_INVALID_GLTF);
        return;
    }
    size_t decoded_size;
    if (!is_base64 || !ga__base64_decoded_size(payload, payload_length, &decoded_size)) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "INVALID_URI", pointer,
                   is_base64 ? "Invalid URI: malformed base64 payload." : "Invalid URI: only base64 data URIs are supported.");
        ga__fail_with(l, GA_ERROR_INVALID_GLTF);
        return;
    }
    if (!ga__charge_buffer_bytes(l, index, decoded_size)) return;
    /* Sized by the payload actually present, never by the declared byteLength. */
    uint8_t* bytes = (uint8_t*)ga__alloc(&l->allocator, decoded_size);
    if (!bytes || !ga__own_block(l, bytes)) {
        ga__free(&l->allocator, bytes);
        ga__fail_with(l, GA_ERROR_OUT_OF_MEMORY);
        return;
    }
    size_t written = 0;
    if (!ga__base64_decode(payload, payload_length, bytes, decoded_size, &written)) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "INVALID_URI", pointer, "Invalid URI: malformed base64 payload.");
        ga__fail_with(l, GA_ERROR_INVALID_GLTF);
        return;
    }
    ga__set_buffer_data(l, index, buffer, bytes, written);
}

static void ga__report_read_failure(loader* l, uint32_t index, ga_result r, const char* what) {
    char pointer[64];
    ga__buffer_pointer(pointer, sizeof pointer, index, "uri");
    if (r == GA_ERROR_PATH_POLICY)
        ga__report(&l->sink, GA_SEVERITY_ERROR, "URI_OUTSIDE_BASE_DIR", pointer,
                   "URI '%s' resolves outside the asset's folder; refused by the path policy.", what);
    else if (r == GA_ERROR_LIMIT_EXCEEDED)
        ga__report(&l->sink, GA_SEVERITY_ERROR, "LIMIT_BUFFER_BYTES", pointer, "File '%s' exceeds the buffer size limit.", what);
    else if (r == GA_ERROR_OUT_OF_MEMORY)
        ;   /* reported through the result alone */
    else
        ga__report(&l->sink, GA_SEVERITY_ERROR, "IO_ERROR", pointer, "Cannot read '%s'.", what);
    ga__fail_with(l, r == GA_ERROR_OUT_OF_MEMORY || r == GA_ERROR_PATH_POLICY || r == GA_ERROR_LIMIT_EXCEEDED ? r : GA_ERROR_IO);
}

static void ga__read_external(loader* l, uint32_t index, ga_buffer* buffer, const char* path) {
    ga_read_file_fn reader = l->options.read_file ? l->options.read_file : ga__default_read_file;
    uint64_t remaining = l->limits.max_buffer_bytes - l->buffer_bytes;
    /* Only byteLength bytes are ever used: a longer file is read no further. */
    if (buffer->byte_length > remaining) { ga__report_read_failure(l, index, GA_ERROR_LIMIT_EXCEEDED, path); return; }
    remaining = buffer->byte_length;
    void* data = NULL;
    size_t size = 0;
    ga_result r;
    if (!l->base_dir && !l->options.read_file) r = GA_ERROR_IO;
    else r = reader(l->options.read_file_user, &l->allocator, l->base_dir ? l->base_dir : "", path, remaining, &data, &size);
    if (r != GA_SUCCESS) { ga__report_read_failure(l, index, r, path); return; }
    if (!ga__own_block(l, data)) { ga__free(&l->allocator, data); ga__fail_with(l, GA_ERROR_OUT_OF_MEMORY); return; }
    if (!ga__charge_buffer_bytes(l, index, size)) return;
    ga__set_buffer_data(l, index, buffer, (const uint8_t*)data, size);
}

/* RFC 3986 (and the validator's Dart Uri.parse): a ':' before the first '/', '?' or '#' ends a scheme,
 * which must be non-empty, start with a letter and hold only letters, digits, '+', '-', '.'. So ":",
 * ":x" and "1a:b" are not URIs (a relative reference spells "./1a:b"). */
static bool ga__scheme_syntax_ok(const char* uri, size_t length) {
    for (size_t i = 0; i < length; i++) {
        char c = uri[i];
        if (c == '/' || c == '?' || c == '#') return true;
        if (c != ':') continue;
        if (i == 0) return false;
        for (size_t k = 0; k < i; k++) {
            char s = uri[k];
            bool letter = (s >= 'a' && s <= 'z') || (s >= 'A' && s <= 'Z');
            if (k == 0 ? !letter : !(letter || (s >= '0' && s <= '9') || s == '+' || s == '-' || s == '.')) return false;
        }
        return true;
    }
    return true;
}

static void ga__load_external_uri(loader* l, uint32_t index, ga_buffer* buffer, ga_uri_kind kind) {
    char pointer[64];
    ga__buffer_pointer(pointer, sizeof pointer, index, "uri");
    if (!ga__scheme_syntax_ok(buffer->uri.data, buffer->uri.length)) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "INVALID_URI", pointer, "Invalid URI '%s': empty or malformed scheme.",
                   buffer->uri.data);
        ga__fail_with(l, GA_ERROR_INVALID_GLTF);
        return;
    }
    if (l->is_glb) ga__report(&l->sink, GA_SEVERITY_INFO, "URI_GLB", pointer, "URI is used in GLB container.");
    if (l->options.skip_external_buffers) return;
    if (kind != GA_URI_RELATIVE) {
        ga__report(&l->sink, GA_SEVERITY_WARNING, "NON_RELATIVE_URI", pointer, "Non-relative URI found: '%s'.", buffer->uri.data);
        if (l->options.allow_any_uri) { ga__read_external(l, index, buffer, buffer->uri.data); return; }
        ga__report(&l->sink, GA_SEVERITY_ERROR, "URI_ABSOLUTE_OR_SCHEME", pointer,
                   "URI '%s' is absolute or has a scheme; refused by the path policy.", buffer->uri.data);
        ga__fail_with(l, GA_ERROR_PATH_POLICY);
        return;
    }
    char path[4096];
    ga_result r = ga__uri_to_relative_path(buffer->uri.data, buffer->uri.length, path, sizeof path);
    if (r == GA_ERROR_PATH_POLICY && l->options.allow_any_uri) { ga__read_external(l, index, buffer, buffer->uri.data); return; }
    if (r == GA_ERROR_PATH_POLICY) { ga__report_read_failure(l, index, r, buffer->uri.data); return; }
    if (r != GA_SUCCESS) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "INVALID_URI", pointer, "Invalid URI '%s'.", buffer->uri.data);
        ga__fail_with(l, GA_ERROR_INVALID_GLTF);
        return;
    }
    ga__read_external(l, index, buffer, path);
}

static void ga__load_buffers(loader* l) {
    ga_document* doc = &l->impl->doc;
    ga_buffer* buffers = (ga_buffer*)(uintptr_t)doc->buffers;
    for (uint32_t i = 0; i < doc->buffer_count; i++) {
        ga_buffer* buffer = &buffers[i];
        char pointer[64];
        ga__buffer_pointer(pointer, sizeof pointer, i, NULL);
        if (!buffer->byte_length) continue;   /* schema error already reported */
        if (buffer->uri.data) {
            ga_uri_kind kind = ga__uri_classify(buffer->uri.data, buffer->uri.length);
            if (kind == GA_URI_DATA) ga__load_data_uri(l, i, buffer);
            else ga__load_external_uri(l, i, buffer, kind);
        } else if (l->is_glb && i == 0) {
            if (!l->glb.bin) {
                ga__report(&l->sink, GA_SEVERITY_ERROR, "BUFFER_MISSING_GLB_DATA", pointer, "Buffer refers to an unresolved GLB binary chunk.");
                ga__fail_with(l, GA_ERROR_INVALID_GLB);
                continue;
            }
            if (l->glb.bin_size >= buffer->byte_length + 4)
                ga__report(&l->sink, GA_SEVERITY_WARNING, "BUFFER_GLB_CHUNK_TOO_BIG", pointer,
                           "GLB-stored BIN chunk contains %llu extra padding byte(s).",
                           (unsigned long long)(l->glb.bin_size - buffer->byte_length));
            ga__set_buffer_data(l, i, buffer, l->glb.bin, l->glb.bin_size);
        }
        /* Other buffers without a URI (meshopt fallbacks, placeholders) stay unloaded: data NULL. */
        if (buffer->data) doc->binary_bytes += buffer->byte_length;
    }
}

/* ---- images ---------------------------------------------------------------------------------- */

/* Like the validator, a referenced image must be readable: a data: URI must decode, a relative file
 * must exist (opened with max_size 0: nothing is read). Problems are INVALID_URI / IO_ERROR at
 * /images/i/uri, which never block loading (gltfanim does not use images). Non-relative URIs get
 * the validator's NON_RELATIVE_URI warning and are not fetched; path-policy refusals are not checked. */
static void ga__check_image(loader* l, uint32_t index, const ga_string* uri) {
    char pointer[64];
    snprintf(pointer, sizeof pointer, "/images/%u/uri", index);
    ga_uri_kind kind = ga__uri_classify(uri->data, uri->length);
    if (kind == GA_URI_DATA) {
        const char *media, *payload;
        size_t media_length, payload_length, decoded;
        bool is_base64;
        if (!ga__data_uri_split(uri->data, uri->length, &media, &media_length, &is_base64, &payload, &payload_length) ||
            (is_base64 && !ga__base64_decoded_size(payload, payload_length, &decoded)))
            ga__report(&l->sink, GA_SEVERITY_ERROR, "INVALID_URI", pointer, "Invalid URI: malformed data URI.");
        return;
    }
    if (!ga__scheme_syntax_ok(uri->data, uri->length)) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "INVALID_URI", pointer, "Invalid URI '%s': empty or malformed scheme.", uri->data);
        return;
    }
    if (kind != GA_URI_RELATIVE) {
        ga__report(&l->sink, GA_SEVERITY_WARNING, "NON_RELATIVE_URI", pointer, "Non-relative URI found: '%s'.", uri->data);
        return;
    }
    char path[4096];
    ga_result r = ga__uri_to_relative_path(uri->data, uri->length, path, sizeof path);
    if (r == GA_ERROR_INVALID_GLTF) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "INVALID_URI", pointer, "Invalid URI '%s'.", uri->data);
        return;
    }
    if (r != GA_SUCCESS || (!l->base_dir && !l->options.read_file)) return;
    ga_read_file_fn reader = l->options.read_file ? l->options.read_file : ga__default_read_file;
    void* data = NULL;
    size_t size = 0;
    r = reader(l->options.read_file_user, &l->allocator, l->base_dir ? l->base_dir : "", path, 0, &data, &size);
    ga__free(&l->allocator, data);
    if (r == GA_ERROR_IO) ga__report(&l->sink, GA_SEVERITY_ERROR, "IO_ERROR", pointer, "Cannot read '%s'.", uri->data);
    else if (r == GA_ERROR_OUT_OF_MEMORY) ga__fail_with(l, r);   /* never swallowed */
}

static void ga__check_images(loader* l) {
    if (!l->options.check_images || l->options.skip_external_buffers) return;
    for (uint32_t i = 0; i < l->parsed.image_count; i++)
        if (l->parsed.image_uris[i].data) ga__check_image(l, i, &l->parsed.image_uris[i]);
}

/* ---- buffer views ---------------------------------------------------------------------------- */

static void ga__decode_meshopt_view(loader* l, uint32_t index, ga_buffer_view* view, const ga_meshopt_view* m) {
    const ga_document* doc = &l->impl->doc;
    char pointer[96];
    snprintf(pointer, sizeof pointer, "/bufferViews/%u/extensions", index);
    const ga_buffer* source = m->buffer >= 0 && (uint32_t)m->buffer < doc->buffer_count ? &doc->buffers[m->buffer] : NULL;
    uint64_t end, decoded_size;
    if (!source || !source->data) return;   /* reported with the buffer */
    if (!ga__meshopt_supported()) {
        const ga_buffer* fallback = &doc->buffers[view->buffer];
        if (fallback->data && view->buffer != m->buffer) { /* the uncompressed fallback the extension allows */
            view->data = fallback->data + view->byte_offset;
            return;
        }
        ga__report(&l->sink, GA_SEVERITY_ERROR, "MESHOPT_UNSUPPORTED", pointer,
                   "This build of gltfanim has no meshopt decoder (GA_WITH_MESHOPT=OFF) and the buffer view has no "
                   "uncompressed fallback.");
        ga__fail_with(l, GA_ERROR_UNSUPPORTED);
        return;
    }
    if (!ga__add_u64(m->byte_offset, m->byte_length, &end) || end > source->byte_length) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "BUFFER_VIEW_TOO_LONG", pointer,
                   "Compressed data does not fit buffer (%d) byteLength (%llu).", m->buffer, (unsigned long long)source->byte_length);
        ga__fail_with(l, GA_ERROR_INVALID_GLTF);
        return;
    }
    if (!ga__mul_u64(m->count, m->byte_stride, &decoded_size) || decoded_size > view->byte_length) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "MESHOPT_INVALID_SIZE", pointer,
                   "count * byteStride (%u * %u) exceeds the buffer view's byteLength (%llu).", m->count, m->byte_stride,
                   (unsigned long long)view->byte_length);
        ga__fail_with(l, GA_ERROR_INVALID_GLTF);
        return;
    }
    if (!ga__charge_buffer_bytes(l, 0, view->byte_length)) return;
    uint8_t* out = (uint8_t*)ga__alloc(&l->allocator, (size_t)view->byte_length);
    if (!out || !ga__own_block(l, out)) { ga__free(&l->allocator, out); ga__fail_with(l, GA_ERROR_OUT_OF_MEMORY); return; }
    memset(out + decoded_size, 0, (size_t)(view->byte_length - decoded_size));
    if (!ga__meshopt_decode(m->mode, m->filter, m->count, m->byte_stride, source->data + m->byte_offset,
                            (size_t)m->byte_length, out)) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "MESHOPT_DECODE_FAILED", pointer,
                   "Meshopt data (mode %s, filter %s) could not be decoded.", m->mode, m->filter);
        ga__fail_with(l, GA_ERROR_INVALID_DATA);
        return;
    }
    view->data = out;
    view->meshopt_compressed = 1;
}

static void ga__resolve_buffer_views(loader* l) {
    ga_document* doc = &l->impl->doc;
    ga_buffer_view* views = (ga_buffer_view*)(uintptr_t)doc->buffer_views;
    for (uint32_t i = 0; i < doc->buffer_view_count; i++) {
        ga_buffer_view* view = &views[i];
        if (view->buffer < 0 || !view->byte_length) continue;
        const ga_buffer* buffer = &doc->buffers[view->buffer];
        uint64_t end;
        if (buffer->byte_length &&
            (!ga__add_u64(view->byte_offset, view->byte_length, &end) || end > buffer->byte_length)) {
            char pointer[64];
            bool offset_alone = view->byte_offset >= buffer->byte_length;
            snprintf(pointer, sizeof pointer, "/bufferViews/%u/%s", i, offset_alone ? "byteOffset" : "byteLength");
            ga__report(&l->sink, GA_SEVERITY_ERROR, "BUFFER_VIEW_TOO_LONG", pointer,
                       "BufferView does not fit buffer (%d) byteLength (%llu).", view->buffer, (unsigned long long)buffer->byte_length);
            ga__fail_with(l, GA_ERROR_INVALID_GLTF);
            continue;
        }
        if (l->parsed.meshopt[i].present) ga__decode_meshopt_view(l, i, view, &l->parsed.meshopt[i]);
        else if (buffer->data) view->data = buffer->data + view->byte_offset;
    }
}

/* ---- nodes ----------------------------------------------------------------------------------- */

/* A static matrix is kept and also decomposed, so the rest pose is TRS like every animated node. */
static void ga__decompose_matrices(loader* l) {
    ga_document* doc = &l->impl->doc;
    for (uint32_t i = 0; i < doc->node_count; i++) {
        ga_node* node = &l->parsed.nodes[i];
        if (!node->has_matrix) continue;
        float t[3], r[4], s[3];
        if (ga__matrix_decompose(node->matrix, t, r, s)) {
            memcpy(node->translation, t, sizeof t);
            memcpy(node->rotation, r, sizeof r);
            memcpy(node->scale, s, sizeof s);
        }
    }
}

/* ---- the pipeline ---------------------------------------------------------------------------- */

static ga_result ga__parse_json_and_document(loader* l, const char* json_text, size_t json_size) {
    if (json_size > l->limits.max_json_bytes) {
        ga__report(&l->sink, GA_SEVERITY_ERROR, "LIMIT_JSON_BYTES", "", "JSON of %zu bytes exceeds the limit of %llu.",
                   json_size, (unsigned long long)l->limits.max_json_bytes);
        return GA_ERROR_LIMIT_EXCEEDED;
    }
    ga_json json;
    ga_result r = ga__json_parse(json_text, json_size, &l->allocator, &l->limits, &l->sink, &json);
    if (r != GA_SUCCESS) return r;
    l->parsed.doc = &l->impl->doc;
    r = ga__parse_document(&json, &l->impl->arena, &l->limits, &l->sink, &l->parsed);
    ga__json_free(&json, &l->allocator);   /* tokens are not needed past this point: lower peak memory */
    l->impl->doc.json_bytes = json_size;
    return r;
}

/* Passes ga_validate's issues on and counts them. Errors keep the validator's severity; only those
 * the load policy marks as blocking fail the load (e.g. not the vertex-data errors of old CesiumMan,
 * which animation never reads). */
static void ga__forward_validation(void* user, const ga_diagnostic* d) {
    loader* l = (loader*)user;
    if (d->severity == GA_SEVERITY_ERROR) {
        l->sink.errors++;
        if (ga__code_blocks_loading(d->code, d->pointer)) l->blocking_validation_errors++;
    } else if (d->severity == GA_SEVERITY_WARNING) l->sink.warnings++;
    else l->sink.infos++;
    if (!l->options.diagnostic || l->validation_delivered >= l->limits.max_diagnostics) return;
    l->validation_delivered++;
    l->options.diagnostic(l->options.diagnostic_user, d);
}

static void ga__run_checks(loader* l) {
    ga_document* doc = &l->impl->doc;
    ga__load_buffers(l);
    ga__check_images(l);
    ga__resolve_buffer_views(l);
    ga__decompose_matrices(l);
    uint32_t before = ga__blocking_errors(l);
    ga_result r = ga__build_hierarchy(doc, l->parsed.nodes, &l->impl->arena, &l->sink);
    ga__stage_result(l, r, before);
    before = ga__blocking_errors(l);
    r = ga__check_accessors(doc, &l->sink);
    ga__stage_result(l, r, before);
    /* ga_validate is safe on partial documents (every index and data range is checked again), so
     * it runs even after errors: one load reports as much as the Khronos validator does. */
    if (!l->options.skip_validation) {
        ga_limits limits = l->limits;
        limits.max_diagnostics = UINT64_MAX;   /* forward_validation caps delivery; it must count every error */
        before = ga__blocking_errors(l);
        r = ga_validate(doc, &limits, ga__forward_validation, l);
        ga__stage_result(l, r, before);
    }
}

static void ga__free_impl(ga_document_impl* impl) {
    if (!impl) return;
    ga_allocator allocator = impl->allocator;
    for (uint32_t i = 0; i < impl->owned_block_count; i++) ga__free(&allocator, impl->owned_blocks[i]);
    ga__free(&allocator, impl->owned_blocks);
    ga__free(&allocator, impl->owned_file);
    ga__arena_free(&impl->arena);
    ga__free(&allocator, impl);
}

static ga_result ga__load_common(const ga_load_options* options, const void* data, size_t size, const char* base_dir,
                             void* owned_file, bool force_glb, ga_document** out) {
    loader l;
    memset(&l, 0, sizeof l);
    if (options) l.options = *options;
    l.limits = ga__limits_with_defaults(options ? &options->limits : NULL);
    l.allocator = ga__allocator_or_default(options ? &options->allocator : NULL);
    ga__sink_init(&l.sink, l.options.diagnostic, l.options.diagnostic_user, l.limits.max_diagnostics);
    l.base_dir = base_dir;
    l.impl = (ga_document_impl*)ga__alloc(&l.allocator, sizeof(ga_document_impl));
    if (!l.impl) { ga__free(&l.allocator, owned_file); return GA_ERROR_OUT_OF_MEMORY; }
    memset(l.impl, 0, sizeof *l.impl);
    l.impl->allocator = l.allocator;
    l.impl->owned_file = owned_file;
    ga__arena_init(&l.impl->arena, &l.allocator);
    l.impl->doc.scene = -1;

    const char* json_text = (const char*)data;
    size_t json_size = size;
    l.is_glb = force_glb || ga__is_glb(data, size);
    if (l.is_glb) {
        ga_result r = ga__glb_parse((const uint8_t*)data, size, &l.sink, &l.glb);
        if (r != GA_SUCCESS) ga__fail_with(&l, r);
        json_text = (const char*)l.glb.json;
        json_size = l.glb.json_size;
        l.impl->doc.is_glb = 1;
    }
    if (json_text || !l.is_glb) {
        ga_result r = ga__parse_json_and_document(&l, json_text ? json_text : "", json_text ? json_size : 0);
        /* A JSON syntax error leaves no document to check. */
        if (r == GA_ERROR_INVALID_GLTF) ga__stage_result(&l, r, 0);
        else if (r != GA_SUCCESS) ga__fail_with(&l, r);
        if (r == GA_SUCCESS || r == GA_ERROR_INVALID_GLTF) ga__run_checks(&l);
    }
    if (l.result == GA_SUCCESS && ga__blocking_errors(&l) > 0)
        l.result = l.deferred != GA_SUCCESS ? l.deferred : GA_ERROR_INVALID_GLTF;
    if (l.result != GA_SUCCESS) {
        ga__free_impl(l.impl);
        return l.result;
    }
    ga__parse_fill_absent_strings(&l.parsed);
    l.impl->doc.error_count = l.sink.errors;
    l.impl->doc.warning_count = l.sink.warnings;
    l.impl->doc.info_count = l.sink.infos;
    *out = &l.impl->doc;
    return GA_SUCCESS;
}

GA_API ga_result ga_load_memory(const ga_load_options* options, const void* data, size_t size, const char* base_dir,
                                ga_document** out_document) {
    if (!out_document) return GA_ERROR_INVALID_ARGUMENT;
    *out_document = NULL;
    if (!data && size) return GA_ERROR_INVALID_ARGUMENT;
    return ga__load_common(options, data ? data : "", size, base_dir, NULL, false, out_document);
}

/* The folder part of a path ("." for a bare file name), copied into `out`. */
static void ga__folder_of(const char* path, char* out, size_t size) {
    const char* slash = strrchr(path, '/');
    if (!slash) { snprintf(out, size, "."); return; }
    size_t n = (size_t)(slash - path);
    if (n == 0) n = 1;   /* "/x.gltf" -> "/" */
    if (n >= size) n = size - 1;
    memcpy(out, path, n);
    out[n] = 0;
}

GA_API ga_result ga_load_file(const ga_load_options* options, const char* path, ga_document** out_document) {
    if (!out_document || !path) return GA_ERROR_INVALID_ARGUMENT;
    *out_document = NULL;
    ga_allocator allocator = ga__allocator_or_default(options ? &options->allocator : NULL);
    ga_limits limits = ga__limits_with_defaults(options ? &options->limits : NULL);
    uint64_t max_size = limits.max_json_bytes;
    if (!ga__add_u64(max_size, limits.max_buffer_bytes, &max_size)) max_size = UINT64_MAX;
    void* data = NULL;
    size_t size = 0;
    ga_result r = ga__read_whole_file(&allocator, path, max_size, &data, &size);
    if (r != GA_SUCCESS) {
        ga_diag_sink sink;
        ga__sink_init(&sink, options ? options->diagnostic : NULL, options ? options->diagnostic_user : NULL, 0);
        if (r == GA_ERROR_LIMIT_EXCEEDED)
            ga__report(&sink, GA_SEVERITY_ERROR, "LIMIT_INPUT_SIZE", "", "File '%s' exceeds the input size limit.", path);
        else if (r != GA_ERROR_OUT_OF_MEMORY)
            ga__report(&sink, GA_SEVERITY_ERROR, "IO_ERROR", "", "Cannot read '%s'.", path);
        return r == GA_ERROR_LIMIT_EXCEEDED || r == GA_ERROR_OUT_OF_MEMORY ? r : GA_ERROR_IO;
    }
    char folder[4096];
    ga__folder_of(path, folder, sizeof folder);
    size_t length = strlen(path);
    bool glb_name = length >= 4 && (strcmp(path + length - 4, ".glb") == 0 || strcmp(path + length - 4, ".GLB") == 0);
    return ga__load_common(options, data, size, folder, data, glb_name, out_document);
}

GA_API void ga_document_free(ga_document* document) {
    ga__free_impl((ga_document_impl*)(void*)document);
}
