#pragma once
/// @file info_type.hpp
/// @brief Information types and whom the information is about (spec section 3, "subjects").

#include <string>

namespace sbcorla {

/// @brief Whether a type held by robot r is about r itself or about one other robot.
enum class Subject : unsigned char { Self, Other };

/// @brief A named kind of information ("f1: own global position").
struct InfoType {
  std::string name;
  Subject about = Subject::Self;
  std::string doc;  ///< human description, free text
};

}  // namespace sbcorla
