#pragma once
/// @file schema.hpp
/// @brief Schemas: the capabilities that turn information types into others.

#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/model/ids.hpp"

namespace sbcorla {

/// @brief The five schema kinds of SB-CoRLA.
enum class SchemaKind : unsigned char { Perceptual, Motor, Communication, Valuation, Learning };

/// @brief Spelling used in files ("perceptual", ...).
std::string_view kindName(SchemaKind kind);

/// @brief Role of a schema instance: communication schemas run as a `Send` node on the
/// sending robot and a `Receive` node on the receiving one; every other schema has `None`.
enum class Role : unsigned char { None, Send, Receive };

/// @brief Spelling used in files: "", "send", "receive".
std::string_view roleName(Role role);

/// @brief A schema definition. Communication schemas use `send`/`receive`, all others
/// `inputs`/`output`; the unused fields hold kNoId / stay empty.
struct Schema {
  std::string name;
  SchemaKind kind = SchemaKind::Perceptual;
  std::vector<SensorId> sensors;  ///< sorted, distinct
  std::vector<TypeId> inputs;     ///< distinct, in file order
  TypeId output = kNoId;
  TypeId send = kNoId;
  TypeId receive = kNoId;
  double cost = 0.0;
  double success = 1.0;

  [[nodiscard]] bool isCommunication() const { return kind == SchemaKind::Communication; }
};

}  // namespace sbcorla
