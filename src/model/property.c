/* Rest values of resolved targets (see property.h). */
#include "model/property.h"

#include "runtime/anim_math.h"

/* Morph weight k of a node as ga_rig rests it: node.weights, else mesh.weights, else 0. */
static float ga__p_node_weight(const ga_document* d, const ga_node* node, uint32_t k) {
    if (node->weights && k < node->weights_count) return node->weights[k];
    if (node->weights && node->weights_count > 0) return 0.0f; /* a shorter node array is padded with zeros */
    const ga_mesh* mesh = &d->meshes[node->mesh];
    return mesh->weights && k < mesh->weights_count ? mesh->weights[k] : 0.0f;
}

static float ga__p_mesh_weight(const ga_mesh* mesh, uint32_t k) {
    return mesh->weights && k < mesh->weights_count ? mesh->weights[k] : 0.0f;
}

/* Weights of a node or mesh: the whole array (element -1) or one element. */
static bool ga__p_weights(const ga_document* d, const ga_resolved_target* t, float* out) {
    uint32_t first = t->element >= 0 ? (uint32_t)t->element : 0;
    uint32_t count = t->element >= 0 ? 1u : t->components;
    for (uint32_t i = 0; i < count; i++) {
        uint32_t k = first + i;
        if (t->object == GA_TARGET_OBJECT_NODE) {
            const ga_node* node = &d->nodes[t->index];
            if (node->mesh < 0 || (uint32_t)node->mesh >= d->mesh_count) return false;
            out[i] = ga__p_node_weight(d, node, k);
        } else if (t->object == GA_TARGET_OBJECT_MESH) {
            out[i] = ga__p_mesh_weight(&d->meshes[t->index], k);
        } else {
            return false;
        }
    }
    return true;
}

/* Node TRS as the rig's rest pose holds them (rotation renormalized, a zero one the identity). */
static bool ga__p_node_trs(const ga_node* node, ga_path path, float* out) {
    switch (path) {
    case GA_PATH_TRANSLATION: memcpy(out, node->translation, sizeof node->translation); return true;
    case GA_PATH_ROTATION: ga__quat_normalize_to(node->rotation, out); return true;
    case GA_PATH_SCALE: memcpy(out, node->scale, sizeof node->scale); return true;
    default: return false;
    }
}

/* The template's constant default, `components` floats (an array element's row has no constant). */
static bool ga__p_constant(const ga_resolved_target* t, float* out) {
    const ga_target_template* row = t->row;
    if (!row || row->default_kind != GA_DEFAULT_CONSTANT || t->components > 4) return false;
    memcpy(out, row->default_value, t->components * sizeof(float));
    return true;
}

/* A value of a modelled object (material, camera, light, node extension): the document holds it,
 * its default filled in by the parser. */
static bool ga__p_located(const ga_document* d, const ga_resolved_target* t, float* out) {
    bool defined = false, parent = false;
    const uint8_t* value = ga__target_locate(d, t->row, t->index, &defined, &parent);
    if (!value || !(defined || (parent && t->row->default_kind != GA_DEFAULT_NONE))) return false;
    if (t->value_type == GA_VALUE_TYPE_BOOL) {
        out[0] = *value ? 1.0f : 0.0f;
    } else if (t->value_type == GA_VALUE_TYPE_INT) {
        uint32_t integer;
        memcpy(&integer, value, sizeof integer);
        out[0] = (float)integer;
    } else {
        if (t->components > 4) return false;
        memcpy(out, value, t->components * sizeof(float));
    }
    return true;
}

bool ga__target_rest_value(const ga_document* d, const ga_resolved_target* t, float* out) {
    if (!d || !t || !out || t->status != GA_TARGET_RESOLVED) return false;
    if (t->path == GA_PATH_WEIGHTS) return ga__p_weights(d, t, out);
    if (t->object == GA_TARGET_OBJECT_NODE && t->path != GA_PATH_POINTER) {
        if (t->index >= d->node_count) return false;
        return ga__p_node_trs(&d->nodes[t->index], t->path, out);
    }
    if (t->row && t->row->location.holder != GA_HOLDER_NONE) return ga__p_located(d, t, out);
    return ga__p_constant(t, out);
}
