#pragma once
// One column table for a tick's sample, written as a JSON array row (the live stream)
// or a CSV row (recordings), so both always carry the same columns in the same order.
#include <string>

#include "io/web/sample_history.hpp"

namespace servopneu::io::web {

// ["time_s","cycle",...]: the column names as a JSON array.
std::string sample_columns_json();
// time_s,cycle,...\n
std::string sample_csv_header();
void append_sample_json(const Sample& sample, std::string& out);  // [v,v,...]
void append_sample_csv(const Sample& sample, std::string& out);   // v,v,...\n

}  // namespace servopneu::io::web
