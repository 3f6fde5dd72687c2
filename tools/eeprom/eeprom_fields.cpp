#include "eeprom_fields.hpp"

#include <fmt/format.h>

namespace eeprom {

namespace {

std::string hex_bytes(const uint8_t* p, size_t n) {
    std::string s;
    for (size_t i = 0; i < n; ++i) s += fmt::format(i ? " {:02x}" : "{:02x}", p[i]);
    return s;
}

nlohmann::json fields_json(const std::vector<Field>& fields, const std::string& prefix) {
    nlohmann::json j = nlohmann::json::object();
    for (const Field& f : fields) j[f.name.substr(prefix.size())] = f.value;
    return j;
}

void compare(const std::vector<Field>& got, const std::vector<Field>& want, std::vector<Difference>& out) {
    for (size_t i = 0; i < got.size() && i < want.size(); ++i)
        if (got[i].value != want[i].value) out.push_back({got[i].name, got[i].value, want[i].value});
}

}  // namespace

std::vector<Field> node_fields(const core::NodeConfig& c) {
    return {{"node.id", std::to_string(c.node_id)},
            {"node.group", std::string(1, game::group_letter(c.group))},
            {"node.role", core::role_name(c.role).p},
            {"node.channel", std::to_string(c.channel)},
            {"node.pan", fmt::format("0x{:04x}", c.pan_id)},
            {"node.level", core::level_name(c.level).p},
            {"node.tx_power", std::to_string(c.tx_power)}};
}

std::vector<Field> experiment_fields(const core::ExperimentConfig& e) {
    return {{"experiment.L", std::to_string(e.L)},
            {"experiment.D", std::to_string(e.D)},
            {"experiment.k", std::to_string(e.k)},
            {"experiment.tau2", std::to_string(e.tau2)},
            {"experiment.w2", std::to_string(e.w2)},
            {"experiment.run_seed", std::to_string(e.run_seed)},
            {"experiment.n_east", std::to_string(e.n_east)},
            {"experiment.n_west", std::to_string(e.n_west)},
            {"experiment.game_index", std::to_string(e.game_index)},
            {"experiment.queue_order", std::to_string(e.queue_order)},
            {"experiment.start_slot", std::to_string(e.start_slot)},
            {"experiment.state_hops", std::to_string(e.state_hops)}};
}

std::string describe_experiment(const core::ExperimentConfig& e) {
    std::string s;
    for (const Field& f : experiment_fields(e)) s += (s.empty() ? "" : " ") + f.name.substr(11) + "=" + f.value;
    return s;
}

std::string describe_key(const Decoded& d) {
    if (d.key_status == core::KeyStatus::Ok) return fmt::format("present (index {}, level {})", d.key_index, d.key_level);
    if (d.key_status == core::KeyStatus::Blank) return "none";
    return fmt::format("{} (the node runs with security off)", core::key_status_name(d.key_status).p);
}

nlohmann::json to_json(const Decoded& d) {
    nlohmann::json node = {{"address", core::kConfigAddress},
                           {"status", core::status_name(d.status).p},
                           {"bytes", hex_bytes(d.raw, core::kConfigSize)}};
    if (d.status == core::ConfigStatus::Ok) node["fields"] = fields_json(node_fields(d.config), "node.");
    nlohmann::json ex = {{"address", core::kExperimentAddress},
                         {"status", core::experiment_status_name(d.experiment_status).p},
                         {"bytes", hex_bytes(d.experiment_raw, core::kExperimentSize)}};
    if (d.experiment_status == core::ExperimentStatus::Ok)
        ex["fields"] = fields_json(experiment_fields(d.experiment), "experiment.");
    nlohmann::json key = {{"address", core::kKeyStoreAddress},
                          {"status", core::key_status_name(d.key_status).p},
                          {"present", d.key_status == core::KeyStatus::Ok}};
    if (d.key_status == core::KeyStatus::Ok) key["fields"] = {{"key_index", d.key_index}, {"level", d.key_level}};
    return {{"node_block", node}, {"experiment_block", ex}, {"key_block", key}};
}

std::vector<Difference> differences(const Decoded& got, const Decoded& want) {
    std::vector<Difference> out;
    if (got.status != want.status)
        out.push_back({"node.status", core::status_name(got.status).p, core::status_name(want.status).p});
    else if (got.status == core::ConfigStatus::Ok)
        compare(node_fields(got.config), node_fields(want.config), out);
    if (got.experiment_status != want.experiment_status)
        out.push_back({"experiment.status", core::experiment_status_name(got.experiment_status).p,
                       core::experiment_status_name(want.experiment_status).p});
    else if (got.experiment_status == core::ExperimentStatus::Ok)
        compare(experiment_fields(got.experiment), experiment_fields(want.experiment), out);
    if (got.key_status != want.key_status)
        out.push_back({"key.status", core::key_status_name(got.key_status).p, core::key_status_name(want.key_status).p});
    else if (got.key_status == core::KeyStatus::Ok && got.key_check != want.key_check)
        out.push_back({"key.key", "another key", "the fleet's key"});   // never the digits
    else if (got.key_status == core::KeyStatus::Ok)
        compare({{"key.index", std::to_string(got.key_index)}, {"key.level", std::to_string(got.key_level)}},
                {{"key.index", std::to_string(want.key_index)}, {"key.level", std::to_string(want.key_level)}}, out);
    return out;
}

}  // namespace eeprom
