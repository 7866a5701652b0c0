// The server's messages in the user's language, by their stable code.
//
// Every error answer of the StarCal API is {"detail": [{"field", "message", "code", "params"}]}:
// `code` names a template of backend/starcal/messages.py and `params` fill its fields ({name},
// {name!r}, {name:g}, {name:.1f}: Python's str.format syntax). The English text is the server's
// own `message` (messages.py is its only copy); this file holds the 简体中文 template of every code
// (a test checks codes and params against messages.py) and renders them; a code it does not know
// (a newer server) shows the server's English text, marked as the server's wording. Used by the field app (js/api.js), the review pages
// (review/common.js, review/downloads.js) and the admin pages (admin/servererrors.js).
import { choiceWord } from "./enums.js";
import { getLanguage } from "./i18n.js";

export const SERVER_MESSAGES = {
  "zh-CN": {
    "accounts.choose_password_different": "请选择与当前密码不同的新密码",
    "accounts.current_password_wrong": "当前密码不正确",
    "accounts.key_for_other": "只有管理员可为其他账户创建密钥；请为自己创建（不填 user_id）或联系管理员",
    "accounts.key_no_accounts": "测站密钥不能管理账户",
    "accounts.key_no_keys": "测站密钥不能创建密钥",
    "accounts.key_no_logout": "测站密钥无法登出：由审核员吊销",
    "accounts.key_no_password": "测站密钥不能修改密码",
    "accounts.key_revoke_owner": "只有创建该密钥的审核员（或管理员）可以吊销它",
    "accounts.last_admin": "{username!r} 是最后一个启用的管理员：请先设置另一位管理员",
    "accounts.password_length": "密码长度为 {min_password_length} 到 200 个字符",
    "accounts.user_exists": "用户 {username!r} 已存在",
    "accounts.username_chars": "1 到 64 个字母、数字或 . _ @ -",
    "arc_length.all_pairs_rejected": "所有星对都被判为粗差而剔除：请检查目标星，或设 options.reject_outliers = false 重新归算以查看原始星对",
    "bursts.span": "连拍 {label!r} 历时 {span:.0f} 秒，超过 {max_burst_span_s:g} 秒：一组连拍是一次照准的各帧；请为每次照准给出各自的标签",
    "arc_length.classic_needs_epoch": "经典模式下观测记录没有 UTC 时，须在此给出当晚日期（ISO 8601 UTC，例如 '2024-03-01T20:00:00Z'）",
    "arc_length.face_all_rejected": "该盘位的每个星对都用到了被剔除的观测",
    "arc_length.no_polaris_in_catalog": "星表中没有北极星（HIP 11767）",
    "arc_length.plan_band": "高度角范围须满足 0 ≤ min_elevation_deg < max_elevation_deg ≤ 89",
    "arc_length.plan_n_stars": "请选择 1 到 60 颗星",
    "arc_length.plan_window": "时间窗须在 60 秒到 6 小时之间",
    "arc_length.reference_target": "请给出参考星名称，例如 'Polaris'",
    "arc_length.reject_sigma": "须为 2 到 100 之间的数（|v| > k·s 中的 k）",
    "arc_length.seconds_min": "须为 ≥ {minimum:g} 的数（秒）",
    "arc_length.terms_list": "请给出项名列表，例如 [\"IE\", \"CA\", \"NPAE\"]",
    "arc_length.unknown_mode": "未知模式 {mode!r}：请用 'compensated'（补偿）或 'classic'（经典）",
    "arc_length.unknown_pairing": "未知配对方式 {pairing!r}：请用以下之一：{pairings}",
    "arc_pointing.no_pairs_fit": "没有可拟合的星对",
    "arc_pointing.pairs_lack_columns": "星对缺少 {args}：请使用本版本的弧长法报告",
    "arc_pointing.pairs_too_few": "{sum} 个星对不足以解算 {m} 个可观测项（{fitted}）：星对数须比项数至少多一个",
    "auth.busy": "同时登录的请求过多：请几秒后再试",
    "auth.key_account_disabled": "该测站密钥所属账户已停用",
    "auth.key_revoked": "测站密钥未知或已吊销：请向审核员申请新密钥",
    "auth.key_unknown": "测站密钥未知或已吊销",
    "auth.role_needed": "此操作需要{role}角色；您当前登录的角色是{role_2}",
    "auth.sign_in": "请登录：发送 bearer 令牌（POST /api/v1/auth/token）或在 X-API-Key 中发送测站密钥",
    "auth.throttled": "登录失败次数过多：请等待 {seconds} 秒后再试",
    "auth.token_invalid": "令牌无效、已过期或已登出：请重新登录",
    "auth.wrong_password": "用户名或密码错误",
    "backup.failed": "{cmd} 失败。技术细节：「{detail}」",
    "backup.memory": "内存中的 SQLite 数据库无法备份或恢复",
    "backup.no_such_directory": "目录不存在：{parent}",
    "backup.no_such_file": "文件不存在：{source}",
    "backup.not_pg_dump": "{source} 不是 pg_dump 自定义格式文件（数据库为 PostgreSQL）",
    "backup.not_sqlite_backup": "{source} 不是 SQLite 备份（数据库为 SQLite）",
    "backup.not_starcal": "{source} 是 SQLite 文件，但不是 StarCal 数据库",
    "backup.target_exists": "{target} 已存在：请换一个文件名（备份从不覆盖）",
    "backup.tool_missing": "未安装 {cmd}：请安装 PostgreSQL 客户端工具（例如 apt-get install postgresql-client）",
    "body.empty": "请求体为空：请发送 JSON 文档",
    "body.json_syntax": "不是有效的 JSON：第 {lineno} 行第 {colno} 列，{problem}",
    "body.non_finite_literal": "{args} 不是有效的 JSON：读数须为有限数值",
    "body.not_utf8": "请求体不是 UTF-8 文本",
    "body.too_deep": "JSON 嵌套过深",
    "bursts.mixed_faces": "连拍 {names!r} 混用了盘{faces}和盘{faces_2}：一组连拍只能是同一颗星在同一盘位的帧（请为每个盘位给出各自的连拍标签）",
    "bursts.mixed_targets": "连拍 {names!r} 混用了 {targets!r} 和 {targets_2!r}：一组连拍只能是同一颗星的帧",
    "catalog.csv_empty": "CSV 中没有恒星",
    "catalog.csv_missing_columns": "CSV 表头缺少 {missing}；应有的列：{csv_columns}",
    "catalog.csv_unknown_columns": "未知的 CSV 列 {unknown}；应有的列：{csv_columns}",
    "catalog.dec_range": "须在 [-90, 90] 之内",
    "catalog.epoch": "历元 {epoch:g}（{year:.1f} 年）不在 {min_year:.0f}-{max_year:.0f} 之内：请给出 TT 儒略日，例如 J1991.25 为 2448349.0625",
    "catalog.must_finite": "须为有限数值",
    "catalog.no_such_file": "文件不存在：{file}",
    "catalog.not_integer": "不是整数：{value!r}",
    "catalog.not_number": "不是数值：{text_value!r}",
    "catalog.os_bsc_empty": "文件中没有 OS-BSC 记录",
    "catalog.os_bsc_place_range": "赤经或赤纬超出范围",
    "catalog.os_bsc_record": "不是 OS-BSC 记录：第 {first}-{last} 列（{column}）为 {text!r}，不是数值",
    "catalog.parallax": "视差 {parallax:g} mas 超出 {low:g} … {high:g} mas",
    "catalog.proper_motion": "自行 {pm:.0f} mas/yr 超过 {max_pm:.0f} mas/yr（11\"/yr）：自行单位为 mas/yr",
    "catalog.ra_range": "须在 [0, 360) 之内",
    "catalog.radial_velocity": "视向速度 {rv:g} km/s 的绝对值超过 {max_rv:,.0f} km/s：视向速度单位为 km/s",
    "catalog.star": "HIP {hip}：{problem}",
    "checker.grade": "等级须为 1 或 2，而不是 {grade!r}",
    "checker.no_such_grade": "规范 {name!r} 没有等级 {grade!r}；它有等级 {grades}",
    "checker.unknown_rule_set": "未知规范 {name!r}；可选：{known}",
    "choice.one_of": "取值应为{expected}",
    "client.error": "客户端出错。技术细节：「{detail}」",
    "client.refused": "{problem}（HTTP {status}）",
    "client.refused_text": "服务器拒绝了请求（HTTP {status}）。技术细节：「{detail}」",
    "config.log_format": "{log_format!r}：请用以下之一：{formats}",
    "config.log_level": "{level!r}：请用以下之一：{levels}",
    "context.reduction_failed": "无法用此输入完成归算。技术细节：「{name}: {detail}」",
    "datetime.date_separator": "年、月、日之间应以 '-' 分隔",
    "datetime.date_time_separator": "日期与时刻之间应以 'T'（或空格）分隔",
    "datetime.day_character": "日数含有非数字字符",
    "datetime.day_range": "日数超出该月的天数",
    "datetime.extra_characters": "末尾有多余的字符",
    "datetime.fraction_missing": "秒的小数点后应有数字",
    "datetime.hour_character": "小时数含有非数字字符",
    "datetime.hour_range": "小时应在 0–23 之间",
    "datetime.minute_character": "分钟数含有非数字字符",
    "datetime.minute_range": "分钟应在 0–59 之间",
    "datetime.month_character": "月份含有非数字字符",
    "datetime.month_range": "月份应在 1–12 之间",
    "datetime.offset_hour": "UTC 偏移的小时应为两位数字（写作 +08:00）",
    "datetime.offset_minute": "UTC 偏移的分钟应为两位数字（写作 +08:00）",
    "datetime.offset_minute_range": "UTC 偏移的分钟应在 0–59 之间",
    "datetime.offset_range": "UTC 偏移须小于 24 小时",
    "datetime.offset_sign": "UTC 偏移应以 '+' 或 '-' 开头（或写作 'Z'）",
    "datetime.second_character": "秒数含有非数字字符",
    "datetime.second_range": "秒应在 0–59 之间",
    "datetime.time_separator": "时、分、秒之间应以 ':' 分隔",
    "datetime.too_short": "太短（日期或时间缺少某一部分）",
    "datetime.year_character": "年份含有非数字字符",
    "datetime.year_zero": "不存在 0 年",
    "db.conflict": "与已存记录冲突（名称、出厂编号或 client_id 已被使用，或引用了不存在的记录）",
    "db.not_storable": "有值无法存储：请检查数值与文本是否超出范围或含不可打印字符",
    "db.out_of_range": "有值超出数据库可存储的范围（数值过大，或文本无法保存）",
    "db.overflow": "数值过大，无法查找或存储。技术细节：「{detail}」",
    "db.unavailable": "数据库繁忙或不可用；请稍后重试",
    "deflection.both_components": "请给出垂线偏差的两个分量（ξ 北向、η 东向，角秒）以将大地坐标换算为天文坐标；天文坐标则两者都不填",
    "document.finite_number": "须为有限数值（NaN 和 Infinity 不是读数）",
    "document.miss_pair": "请同时给出 miss_x_{unit} 和 miss_y_{unit}（星像在相机坐标系中相对视准轴的偏移）",
    "document.miss_units": "请以角秒或像素给出脱靶量，不能同时给出",
    "document.not_object": "文档必须是 JSON 对象",
    "document.unknown_field": "未知字段（请检查拼写；交换格式见 README）",
    "eop.file_name": "请给出文件本身的名称，例如 finals2000A.data",
    "eop.no_rows": "{path} 中没有地球定向参数行",
    "eop.no_such_file": "文件不存在：{path}",
    "eop.no_upload": "没有 EOP 上传 {upload_id}：`GET /api/v1/eop` 可列出全部",
    "eop.not_finals": "{path} 不是 IERS finals2000A / Bulletin A 文件。请从 IERS 下载 finals2000A.all、finals2000A.data 或 finals2000A.daily 后重试。技术细节：「{detail}」",
    "eop.not_text_file": "{file} 不是文本文件（UTF-8）",
    "eop.plain_file_name": "请给出普通文件名，例如 finals2000A.data（字母、数字、'.'、'_'、'-'；不含路径，不以 '.' 开头）",
    "eop_checks.bulletin_b_range": "第 {line_no} 行：{name} = {v} {unit}：其绝对值须小于 {limit:g} {unit}；该文件未被采用",
    "eop_checks.dut1_range": "第 {line_no} 行：UT1-UTC = {dut1} 秒：|UT1-UTC| 总是小于 {max_dut1_s:g} 秒；该文件未被采用",
    "eop_checks.flag": "第 {line_no} 行：{what} 标志为 {value!r}：须为 'I'（实测）或 'P'（预报）；该文件未被采用",
    "eop_checks.gap": "第 {line_no} 行：MJD {prev:.2f} 与 {mjd:.2f} 之间相隔 {value:.0f} 天（至多 {max_gap_days:.0f} 天）；该文件未被采用",
    "eop_checks.measured_after_predicted": "第 {line_no} 行：实测的 {what} 值出现在预报值之后（预报始于第 {predicted_since} 行）：预报值应在最后；该文件未被采用",
    "eop_checks.mjd_order": "第 {line_no} 行：MJD {mjd:.2f} 未接在 {prev:.2f} 之后：日期须递增；该文件未被采用",
    "eop_checks.no_mjd": "第 {line_no} 行：第 8-15 列没有 MJD；该文件未被采用",
    "eop_checks.no_rows": "文件中没有 finals2000A 行；该文件未被采用",
    "eop_checks.not_a_row": "第 {line_no} 行：不是 finals2000A 行（MJD 在第 8-15 列，x 19-27，y 38-46，UT1-UTC 59-68）；该文件未被采用",
    "eop_checks.polar_motion_range": "第 {line_no} 行：极移 {name} = {v} 角秒：|{name}| 须小于 {max_pole_arcsec:g} 角秒；该文件未被采用",
    "eop_checks.values_after_gap": "第 {line_no} 行：在无值的行（始于第 {values_ended_at} 行）之后又出现了数值；该文件未被采用",
    "equal_altitude.group_missing": "部分观测标注了组而此条没有：请为每条观测给出组标签",
    "equal_altitude.group_span": "组 {g!r} 的观测相隔 {value:.2f} 天：一组即一个测段（至多 {max_group_span_h:g} 小时）；请为每个测段给出各自的组标签",
    "equal_altitude.group_too_few_sightings": "组 {g!r} 有 {sum} 次观测：至少需要多于 {value} 次",
    "equal_altitude.group_too_few_stars": "组 {g!r} 只有 {n_stars} 颗星：解算纬度、经度和高度项至少需要 {min_stars} 颗星（规范要求 12 到 16 颗）",
    "equal_altitude.needs_site": "等高法需要近似测站位置（latitude_deg、longitude_deg、height_m）作为起点：地图或平板 GNSS 位置即可",
    "equal_altitude.no_convergence": "等高法解算从近似测站位置出发未能收敛：请给出误差在几度以内的 site.latitude_deg / longitude_deg，并检查目标星",
    "equal_altitude.plan_altitude": "请选择 10° 到 80° 之间的高度角",
    "equal_altitude.plan_n_stars": "请选择 3 到 40 颗星（规范要求 12–16 颗）",
    "equal_altitude.plan_window": "时间窗须在 10 分钟到 4 小时之间",
    "exports.no_reduction": "测段 {session_id} 尚无已保存的归算结果：请先归算",
    "faces.face_right_azimuth_off": "盘右方位与其盘左配对在去掉 180° 后相差 {wrap_pi:.1f}°：请按度盘上的读数给出盘右方位（约为盘左 + 180°）",
    "history.no_session": "没有测段 {session_id}",
    "http.error": "请求失败（HTTP {status}）。技术细节：「{detail}」",
    "http.method_not_allowed": "不允许此请求方法",
    "http.not_found": "未找到",
    "json.control_character": "文本中有控制字符（制表符或换行）：请写作 \\t 或 \\n",
    "json.expecting_colon": "键之后应为 ':'",
    "json.expecting_comma": "两项之间应为 ','",
    "json.expecting_property_name": "此处应为双引号中的键名",
    "json.expecting_value": "此处应为一个值（数值、双引号中的文本、true、false、null、列表或对象）",
    "json.extra_data": "JSON 文档结束后还有多余的内容",
    "json.invalid_escape": "文本中有无效的反斜杠转义",
    "json.syntax": "语法错误",
    "json.trailing_comma": "右括号前多了一个逗号",
    "json.unterminated_string": "文本缺少结尾的双引号",
    "length.list_max": "列表至多 {max_length} 项，实际 {actual_length} 项",
    "length.list_min": "列表至少 {min_length} 项，实际 {actual_length} 项",
    "length.text_max": "文本至多 {max_length} 个字符",
    "length.text_min": "文本至少 {min_length} 个字符",
    "lifecycle.no_reduction": "测段没有已存的归算结果",
    "lifecycle.own_key": "它是通过您为其他账户创建的测站密钥 {prefix!r}（{name}）记录的",
    "lifecycle.own_session": "这是您自己的测段",
    "lifecycle.reduction_outdated": "归算版本 {version} 未使用测段当前的观测（此后剔除有变动）",
    "low_elevation.below_minimum": "{el_deg:g}° 低于最低高度角 {min_elevation_deg:g}°：此处大气折射的不确定度为 {u:.1f}\"（{uncertainty}）；请观测更高的星、剔除该读数，或设置 options.min_elevation_deg 覆盖",
    "low_elevation.degrees": "须为 0 到 90 之间的度数",
    "low_elevation.uncertainty_raytrace": "温度递减率偏差 1 K/km 时的变化",
    "low_elevation.uncertainty_two_term": "各读数高度角和气象条件下光线追踪与两项公式之差",
    "low_elevation.unknown_model": "未知模型 {name!r}：请用 {models}",
    "miss_distance.beyond_field": "{v:g}″ 超出视场（±{value:g}″，camera.field_of_view_{axis}_arcsec {fov:g}″）：不是本相机的像；请检查偏移量的单位，或剔除该帧",
    "miss_distance.needs_camera": "sightings[{first}] 等另外 {value} 条观测带有脱靶量：请给出仪器的 camera 块（camera.rotation_deg，像素单位时还需 camera.plate_scale_arcsec_per_px）",
    "miss_distance.needs_plate_scale": "以像素给出的脱靶量需要 camera.plate_scale_arcsec_per_px（或给出 miss_x_arcsec）",
    "options.grade": "须为 1 或 2",
    "options.number_range": "须为 {lo:g} 到 {hi:g} 之间的数",
    "options.reject_sigma": "请用 0（不剔除）或至少 2",
    "options.text": "须为文本",
    "options.unknown": "未知选项；已知：{options}",
    "pairing.label_ambiguous": "配对标签 {label!r} 对应 {n_mates} 次北极星观测：请只给一次北极星观测（或前后夹住该星的两次）此标签",
    "pairing.label_missing": "配对方式 'explicit' 要求每条恒星观测都有配对标签",
    "pairing.no_pair": "没有北极星–恒星星对：观测中没有{what}；弧长法需要先后观测北极星和至少一颗其他恒星",
    "personal_equation.epoch_format": "epoch_utc {value!r} 不是 ISO 8601 时刻",
    "personal_equation.no_epoch": "报告中没有 epoch_utc：请给出 starcal 生成的等高法报告",
    "personal_equation.no_personal_equation": "报告中没有 personal_equation_s：请在设置 known_longitude_deg 后归算基准点观测",
    "personal_equation.not_equal_altitude": "不是等高法报告（method 须为 'equal_altitude'）",
    "personal_equation.not_json": "{path} 不是 JSON：第 {lineno} 行第 {colno} 列，{problem}",
    "personal_equation.not_utf8": "{path} 不是 UTF-8 文本",
    "personal_equation.post_before_pre": "POST（{epoch_utc}）早于 PRE（{epoch_utc_2}）：请先给出测前检定",
    "planning.height": "须在 [-500, 9000] 米之内",
    "planning.latitude": "须为 [-90, 90] 度之内的数",
    "planning.longitude": "须为 [-180, 360] 度之内的数",
    "pointing.fit_or_terms": "请只给出 fit（拟合报告：保留其 {key}）或 terms 之一，不能同时给出",
    "pointing.json_syntax": "不是有效的 JSON：第 {lineno} 行第 {colno} 列，{problem}",
    "pointing.lengths_differ": "{n_azimuth_deg} 个方位但 {n_elevation_deg} 个高度角：每个读数各给一个",
    "pointing.model_or_id": "请只给出 model（{{项: 角秒}}）或 pointing_model_id（已存模型）之一",
    "pointing.n_points": "须为拟合的点数（正整数）",
    "pointing.not_fit_report": "不是指向模型拟合报告（method {value!r}）：请发送 POST /api/v1/pointing/fit 的应答",
    "pointing.not_utf8": "{path} 不是 UTF-8 文本",
    "pointing.one_source": "请只给出 tpoint（文件文本）、document（时角法交换文档）或 session_id 之一；收到：{given}",
    "pointing.sigma": "须为有限的非负角秒数",
    "pointing.terms_or_fit": "请给出 terms（{{项: 角秒}}）或 fit（POST /api/v1/pointing/fit 的报告）",
    "pointing.zenith": "模型在此高度角发散（天顶附近的 tan E、sec E）：请改正 89.9° 以下的读数",
    "pointing_export.database": "无法读取数据库：STARCAL_DATABASE_URL 是否为已迁移的 StarCal 数据库（starcal serve --migrate-only）？技术细节：「{detail}」",
    "pointing_export.no_key": "请把 STARCAL_API_KEY 设为测站密钥以从 --server 读取",
    "pointing_export.no_session": "数据库中没有测段 {session_id}",
    "pointing_export.server_url": "{server!r}：请给出服务器网址，例如 http://starcal:8000",
    "pointing_export.session_id": "测段编号从 1 开始",
    "pointing_export.unreachable": "无法连接服务器。技术细节：「{detail}」",
    "pointing_model.clip_sigma": "clip_sigma 须为正数（例如 3）",
    "pointing_model.correlation_limit": "correlation_limit 须在 0 到 1 之间（例如 0.95）",
    "pointing_model.fitted_and_fixed": "{key} 既被拟合又被固定：只能列在一处",
    "pointing_model.fixed_value": "固定项需要有限的角秒值",
    "pointing_model.lengths_differ": "观测与原始方位/高度角数组长度须相同",
    "pointing_model.no_such_point": "点 {k} 不存在：共有 {n} 个点（0..{value}）",
    "pointing_model.no_terms": "没有要拟合的项；请从以下选择：{terms}",
    "pointing_model.not_excluded": "点 {i} 未被剔除：无需恢复",
    "pointing_model.tf_hece": "TF 与 HECE 是高度角的同一函数（ΔE ∝ cos E，符号相反）：只拟合其中之一",
    "pointing_model.too_few_points": "{size} 个点给出 {value} 个方程：不足以解 {m} 个项；方程数须比项数至少多一个（恢复点或少拟合几项）",
    "pointing_model.unknown_term": "未知项 {t!r}；StarCal 可拟合：{terms}",
    "pointing_model.unknown_term_name": "未知项 {name!r}；StarCal 可拟合：{terms}",
    "pointing_models.arc_only": "已存指向模型用于弧长法归算；本测段的方法是{method!r}",
    "pointing_models.arc_only_document": "已存指向模型用于弧长法归算；本文档的方法是{value!r}",
    "pointing_models.id": "请给出已存指向模型的 id（正整数；GET /api/v1/instruments/{{id}}/pointing-models 可列出）",
    "pointing_models.id_or_model": "请只给出 pointing_model_id（已存模型）或 pointing_model（{{项: 角秒}}）之一",
    "pointing_models.not_found": "不存在编号为 {ident} 的指向模型",
    "pointing_models.other_instrument": "指向模型 {ident}（{name!r}）属于仪器 {instrument_id}，而不是本测段的仪器 {instrument_id_2}：请使用为该仪器拟合的模型",
    "pointing_session.error_without_value": "{term} 有误差但模型项中没有其值",
    "pointing_session.errors_object": "请以 {{项: sigma_角秒 或 null}} 给出误差",
    "pointing_session.model_object": "请以 {{项: 角秒值}} 给出模型，例如 {{\"IA\": 1209.2, \"IE\": -12.5}}",
    "pointing_session.sigma": "须为有限的非负角秒数（或 null）",
    "pointing_session.time_angle_only": "指向模型拟合于时角法测段（精确 UTC 与实测测站）；本文档的方法是{method!r}",
    "pointing_session.too_large": "{value:g}″ 超过 3°：不是指向模型项（单位为角秒）",
    "pointing_session.value": "须为有限的角秒数",
    "push.attempts": "至少尝试 1 次",
    "push.batch": "每次请求给出 1..{max_batch} 条观测",
    "push.created_empty": "已创建测段 {session_id}，但其中没有任何观测：请修正文件后用 --session {session_id} 推送",
    "push.no_key": "请把 {env_key} 设为测站密钥（由审核员创建：POST /api/v1/api-keys；只显示一次）",
    "push.not_json": "{path} 既不是 UTF-8 JSON 也不是缓存文件",
    "push.server_url": "{url!r}：请给出服务器网址，例如 http://starcal:8000",
    "push.session_needed": "请给出 --session ID（要存入的测段）或 --create-session",
    "push.spool_session": "缓存文件保存了每条观测的测段：FILE 为缓存文件时不要给 --session、--create-session 和 --spool",
    "range.ge": "应大于或等于 {ge}",
    "range.gt": "应大于 {gt}",
    "range.le": "应小于或等于 {le}",
    "range.lt": "应小于 {lt}",
    "record.not_found": "不存在编号为 {id} 的{what}",
    "reduce.option_syntax": "{item!r}：请以 KEY=VALUE 给出，KEY 为选项名，例如 mode 或 fit_pointing_terms",
    "reductions.all_excluded": "所有观测都被剔除：没有可归算的数据",
    "reductions.unknown_method": "未知方法 {method!r}",
    "reductions.utc_required": "此方法必需：请给出 UTC 时刻",
    "registers.blank_name": "请给{what}一个不全是空白的名称",
    "registers.campaign_dates": "测量任务的结束早于开始",
    "registers.campaign_exists": "已存在名为 {name!r} 的测量任务",
    "registers.catalog_exists": "已存在名为 {other!r} 的星表（名称按 Unicode NFKC 规范化后比较）",
    "registers.deflection_both": "大地坐标须给出垂线偏差的两个分量（deflection_xi_arcsec 与 deflection_eta_arcsec），天文坐标则两者都不填",
    "registers.name_exists": "已存在名为 {other!r} 的{what}（名称按 Unicode NFKC 规范化后比较）",
    "registers.no_site": "不存在编号为 {site_id} 的测站",
    "registers.null_required": "{field} 不能清空：请给出一个值，或不传该字段以保持不变",
    "registers.serial_exists": "出厂编号为 {serial!r} 的仪器已存在",
    "registers.site_in_use": "测站 {name!r} 被 {sessions} 个测段和 {base_points} 个基准点引用：引用期间不能删除；请保留它，或先让这些记录改用其他测站",
    "registers.base_point_in_use": "基准点 {name!r} 被 {sessions} 个测段和 {campaigns} 个测量任务引用：引用期间不能删除；请保留它，或先让这些记录改用其他基准点",
    "registers.instrument_in_use": "仪器 {name!r} 被 {sessions} 个测段、{campaigns} 个测量任务和 {pointing_models} 个指向模型引用：引用期间不能删除；请保留它（其历史随之保留）",
    "registers.campaign_in_use": "测量任务 {name!r} 含有 {sessions} 个测段：含有测段期间不能删除；请保留它，或先将这些测段移出该任务",
    "registers.catalog_in_use": "星表 {name!r} 被 {sessions} 个测段（{reductions} 次归算）使用：不能删除，这些归算需要其中的恒星；请保留它",
    "registers.catalog_builtin": "星表 {name!r} 是内置的 Hipparcos-2 星表：不能删除；若不想让新测段使用它，请将另一个星表设为默认",
    "registers.catalog_default": "星表 {name!r} 是新测段默认使用的星表：请先将另一个星表设为默认，再删除此星表",
    "registers.catalog_default_off": "星表 {name!r} 是默认星表：若要更改，请将另一个星表设为默认（在该星表上设 is_default: true）",
    "request.duplicate_key": "同一 JSON 对象中键 {key!r} 出现了两次：每个字段只发送一次",
    "request.finite_number": "须为有限数值（不接受 NaN 和 Infinity）",
    "request.invalid": "值无效（校验类型 {type}）。技术细节：「{detail}」",
    "request.invalid_request": "请求无效",
    "request.json_invalid": "不是有效的 JSON：{problem}",
    "request.long_integer": "数值超过 {max_int_digits} 位：请以普通数值发送读数",
    "request.required": "必填",
    "request.timezone": "请给出时区：UTC 时刻以 'Z' 或 '+00:00' 结尾",
    "request.too_large": "请求体超过 {max_bytes} 字节：请每次发送更少的观测",
    "request.unknown_field": "未知字段（请检查拼写）",
    "review.already": "观测 {sighting_id} 已是{state_now}状态",
    "review.comment_required": "请填写意见：说明批准或退回该测段的理由",
    "review.reason_required": "请给出剔除或恢复此读数的理由",
    "scopes.ingest_only": "此测站密钥为录入权限：只能读取计划和星表，并在自己的测段中记录观测（如需其他权限请向审核员申请）",
    "scopes.read_only": "此测站密钥为只读权限：只能读取",
    "serve.listen": "无法在 {host}:{port} 上监听。技术细节：「{detail}」",
    "serve.migrate_flags": "--migrate-only 与 --no-migrate 互相矛盾",
    "serve.port_in_use": "{host} 上的端口 {port} 已被占用（另一个 starcal serve？）：请停止该程序或换一个 --port",
    "server.internal": "服务器内部错误：服务器已按此 request_id 记录日志；请报告此问题",
    "sessions.approval_needs_reduction": "批准需要当前观测的已存归算结果：{why}。观测员撤回提交、归算（POST .../reduce）后重新提交，或由审核员退回",
    "sessions.approved_immutable": "测段已批准，不能再修改；更正请记录在新测段中，或记录为未批准测段的新归算版本",
    "sessions.batch_too_large": "每次请求至多 {max_batch} 条观测",
    "sessions.comment_supervisor": "只有审核员可以填写审核意见",
    "sessions.create_own_only": "观测员和录入测站密钥只能为自己创建测段",
    "sessions.decide_supervisor": "只有审核员可以批准或退回测段",
    "sessions.empty_list": "观测列表为空",
    "sessions.exclusion_reason": "请给出剔除此读数的理由",
    "sessions.four_eyes": "四眼原则：您不能批准此测段：{conflicts}；{advice}",
    "sessions.four_eyes_other": "须由另一位审核员批准",
    "sessions.four_eyes_override": "填写 override_reason 可越权批准（记入审计）",
    "sessions.frozen": "测段已提交审核并冻结：请先撤回提交（PATCH status \"draft\"；审核员也可退回），修改后再提交",
    "sessions.no_reduction_version": "测段 {session_id} 没有归算版本 {version}",
    "sessions.no_sighting": "测段 {id} 中没有观测 {sighting_id}",
    "sessions.no_sightings": "测段还没有观测",
    "sessions.nothing_to_submit": "测段没有可提交的观测",
    "sessions.override_reason": "override_reason 仅供管理员批准四眼原则会拒绝的测段时使用；请不要填写",
    "sessions.own_only": "观测员和录入测站密钥只能修改自己的测段",
    "sessions.sighting_body": "请发送一条观测（JSON 对象）或观测的 JSON 列表",
    "sessions.sighting_not_object": "观测必须是 JSON 对象",
    "sessions.submit_owner": "只有观测员本人（或审核员）可以提交或撤回测段",
    "sessions.transition": "{status}的测段不能变为{new_status}",
    "star.unknown": "未知恒星 {name!r}。请使用 HIP 编号（例如 'HIP 11767'）、专名、拜耳名（'alpha UMi'、'α UMi'）或中文星名（'勾陈一'）。",
    "star.unknown_suggest": "未知恒星 {name!r}。您是否指：{suggestions}？请使用 HIP 编号（例如 'HIP 11767'）、专名、拜耳名（'alpha UMi'、'α UMi'）或中文星名（'勾陈一'）。",
    "stars.no_targets": "未给出目标星",
    "stars.not_in_catalog": "HIP {hip}（{name!r}）不在星表 {name_2!r} 中",
    "text.nul": "文本不能包含 NUL 字符",
    "text.pattern": "文本格式应符合 '{pattern}'",
    "text.surrogate": "文本须为有效的 Unicode（收到了孤立的代理字符）",
    "time_angle.approximate_site": "测站被标记为近似：时角法需要实测坐标（0.5° 的误差在残差中即 1800\"）；请以 approximate=false 给出实测坐标，或改用弧长法",
    "time_angle.needs_site": "时角法需要测站的实测坐标：请给出 site.latitude_deg、site.longitude_deg 和 site.height_m（或改用不需要测站坐标的弧长法）",
    "tpoint_export.no_face_left": "所有读数都是盘右：TPOINT 高度方位记录为盘左；请导出含盘左读数的测段",
    "tpoint_file.convention": "未知方位约定 {azimuth_convention!r}；请用以下之一：{conventions}",
    "tpoint_file.convention_name": "未知方位约定 {convention!r}；请用以下之一：{conventions}",
    "tpoint_file.date": "日期 {date} 不是有效的日历日期（年 月 日）",
    "tpoint_file.dms": "度分秒角度中分和秒须满足 0 ≤ m, s < 60：{body!r}",
    "tpoint_file.empty": "空文件：TPOINT 文件以标题行开头，然后是 ': ALTAZ'、运行参数行，以及每颗星一条记录",
    "tpoint_file.found_numbers": " {n} 个数",
    "tpoint_file.found_text": "非数值",
    "tpoint_file.height": "高程 {h:g} 米超出范围（-500..9000）",
    "tpoint_file.humidity": "相对湿度 {rh:g} 须为 0..1 之间的小数",
    "tpoint_file.latitude": "纬度 {latitude} 不是有效纬度（±度 分 秒，|φ| ≤ 90°）",
    "tpoint_file.more_lines": "另有 {n_rest} 行无法读取，未逐一列出：这是 TPOINT ALTAZ 文件吗？",
    "tpoint_file.no_altaz": "没有 ': ALTAZ' 选项：TPOINT 会把此文件当作赤道坐标（时角/赤纬），StarCal 不拟合此类数据；若记录为方位/高度角，请在标题后加上 ': ALTAZ'",
    "tpoint_file.no_parameters": "没有运行参数行（纬度 度分秒、日期 年月日、温度、气压、高程、湿度），也没有记录",
    "tpoint_file.no_records": "运行参数之后没有观测记录",
    "tpoint_file.observed_azimuth": "观测方位 {value:g}° 超出范围（-360..720）",
    "tpoint_file.observed_elevation": "观测高度角 {value:g}° 不是有效高度角（-90..90）",
    "tpoint_file.option_late": "选项 {body!r} 出现在运行参数行之后：选项应位于标题与运行参数之间",
    "tpoint_file.parameters_count": "运行参数行有 {n_vals} 个数；至多 12 个（纬度 度分秒、日期 年月日、温度、气压、高程、湿度、波长、温度递减率）",
    "tpoint_file.parameters_expected": "应为运行参数行：纬度（±度 分 秒）、UTC 日期（年 月 日），然后是温度 °C、气压 hPa、高程 m、相对湿度 0..1；实际为 {text!r}",
    "tpoint_file.pressure": "气压 {p:g} hPa 超出范围（0..1200）",
    "tpoint_file.raw_azimuth": "原始方位 {value:g}° 超出范围（-360..720）",
    "tpoint_file.raw_elevation": "原始高度角 {value:g}° 不是有效高度角（-90..90）",
    "tpoint_file.record_numbers": "应为 4 个数（观测方位、观测高度角、原始方位、原始高度角，单位度；或 12 个度分秒），其后可跟恒星时（时 分）；实际为{found}：{body!r}",
    "tpoint_file.record_values": "{problems}",
    "tpoint_file.run_parameters": "运行参数：{problem}",
    "tpoint_file.temperature": "温度 {t:g} °C 超出范围（-80..60）",
    "tpoint_file.wavelength": "波长 {wl:g} µm 超出范围",
    "type.bool": "须为 true 或 false",
    "type.bool_text": "应为有效的布尔值，无法解析输入",
    "type.date": "应为 YYYY-MM-DD 格式的有效日期（例如 2024-03-01）：{reason}",
    "type.date_format": "应为 YYYY-MM-DD 格式的有效日期，例如 2024-03-01",
    "type.date_only": "请给出不含时刻的日期，例如 2024-03-01",
    "type.datetime": "应为 ISO 8601 格式的有效日期时间（例如 2024-03-01T21:15:30Z）：{reason}",
    "type.datetime_format": "应为 ISO 8601 格式的有效日期时间，例如 2024-03-01T21:15:30Z",
    "type.datetime_type": "应为有效的日期时间",
    "type.integer": "须为整数（不能是文本、true 或 false）",
    "type.integer_fraction": "应为整数，收到的数带有小数部分",
    "type.integer_text": "应为有效整数，无法把文本解析为整数",
    "type.iso_text": "须为 ISO 8601 文本，例如 2024-03-01T21:15:30Z（日期则如 2024-03-01），不能是数值",
    "type.list": "须为 JSON 列表",
    "type.number": "须为数值（不能是文本、true 或 false）",
    "type.number_text": "应为有效数值，无法把文本解析为数值",
    "type.object": "须为 JSON 对象",
    "type.text": "须为文本（用双引号）",
    "type.timezone": "应带有时区信息",
    "type.year_range": "年份 {year} 不在 {min_year}..{max_year} 之内：请检查日期",
    "user.exists": "用户 {username!r} 已存在：请用 `starcal user passwd`",
    "user.no_such_user": "没有用户 {username!r}：请查看 `starcal user list`",
    "user.passwords_differ": "两次输入的密码不一致",
  },
};

/** Params that carry an English word of a fixed set (record kinds, statuses, roles), and those words. */
const TERM_PARAMS = new Set(["what", "status", "new_status", "role", "role_2", "state_now"]);
export const SERVER_TERMS = {
  "zh-CN": {
    site: "测站", "base point": "基准点", instrument: "仪器", user: "用户", campaign: "测量任务",
    "station key": "测站密钥", catalog: "星表", session: "测段", "pointing model": "指向模型",
    "EOP upload": "EOP 上传", sighting: "观测", reduction: "归算",
    draft: "草稿", submitted: "已提交", approved: "已批准", returned: "已退回",
    observer: "观测员", supervisor: "审核员", admin: "管理员",
    excluded: "已剔除", included: "已恢复",
    Polaris: "北极星", "star (other than Polaris)": "北极星以外的恒星",
    "polar-motion": "极移", "UT1-UTC": "UT1-UTC",
  },
};

/** How each language marks text that is the server's own (English) wording. */
const SERVER_WORDING = { en: "{message}", "zh-CN": "（服务器原文）{message}" };

function isMessage(v) {
  return v !== null && typeof v === "object" && !Array.isArray(v) && typeof v.code === "string";
}

/** Python's repr() of a string: single quotes unless it holds one and no double quote. */
function pyRepr(s) {
  const q = s.includes("'") && !s.includes('"') ? '"' : "'";
  return q + s.replace(/\\/g, "\\\\").replace(new RegExp(q, "g"), `\\${q}`) + q;
}

/** Python's "{:g}": 6 significant digits, trailing zeros dropped, exponent outside 1e-4..1e6. */
function pyG(x) {
  if (!Number.isFinite(x)) return x > 0 ? "inf" : x < 0 ? "-inf" : "nan";
  if (x === 0) return "0";
  const exp = Math.floor(Math.log10(Math.abs(Number(x.toPrecision(6)))));
  if (exp < -4 || exp >= 6) {
    return x.toExponential(5).replace(/\.?0+e/, "e").replace(/e([+-])(\d)$/, "e$10$2");
  }
  return String(Number(x.toPrecision(6)));
}

/** Python's repr() of a plain value (text, number, true/false, null). */
function pyValue(v) {
  if (typeof v === "string") return pyRepr(v);
  if (v === null || v === undefined) return "None";
  if (typeof v === "boolean") return v ? "True" : "False";
  return String(v);
}

/**
 * A list of allowed values (choice.one_of's ``expected``): in English as pydantic says it
 * ('a', 'b' or 'c', messages.py renders the same), in zh-CN each value in the words of
 * enums.js (a value of no enum, e.g. a term name or format id, as sent) joined 、 … 或.
 */
function choices(values, lang) {
  const zh = lang === "zh-CN";
  const items = values.map((v) => (zh && choiceWord(v, lang)) || pyValue(v));
  if (items.length < 2) return items.join("");
  return items.slice(0, -1).join(zh ? "、" : ", ") + (zh ? "或" : " or ") + items[items.length - 1];
}

/** One field of a template: conversion ("r") and format spec ("g", ".2f", ",.0f") as Python does them. */
function field(value, conversion, spec, lang) {
  if (isMessage(value)) return render(value.code, value.params || {}, lang);
  if (Array.isArray(value) && value.length && value.every(isMessage)) {
    return value.map((v) => render(v.code, v.params || {}, lang)).join(lang === "zh-CN" ? "；" : "; ");
  }
  if (Array.isArray(value)) return choices(value, lang);
  if (conversion === "r") return typeof value === "string" ? pyRepr(value) : String(value);
  if (spec && typeof value === "number") {
    if (spec === "g") return pyG(value);
    const m = spec.match(/^(,?)\.(\d+)f$/);
    if (m) {
      const digits = Number(m[2]);
      return m[1] ? value.toLocaleString("en-US", { minimumFractionDigits: digits, maximumFractionDigits: digits })
        : value.toFixed(digits);
    }
  }
  if (value === null || value === undefined) return "None";
  if (typeof value === "boolean") return value ? "True" : "False";
  return String(value);
}

/** The template of ``code`` in ``lang`` with ``params`` filled in (undefined: an unknown code). */
export function render(code, params = {}, lang = getLanguage()) {
  const table = /** @type {Record<string, Record<string, string>>} */ (SERVER_MESSAGES)[lang];
  const template = table ? table[code] : undefined;
  if (template === undefined) return undefined;
  const terms = SERVER_TERMS[lang] || {};
  return template.replace(/\{\{|\}\}|\{(\w+)(?:!(\w))?(?::([^}]*))?\}/g, (m, name, conversion, spec) => {
    if (m === "{{") return "{";
    if (m === "}}") return "}";
    let value = params[name];
    if (TERM_PARAMS.has(name) && typeof value === "string" && terms[value] !== undefined) value = terms[value];
    return field(value, conversion, spec, lang);
  });
}

/** True when this client has a template for ``code``. */
export function knownCode(code) {
  return typeof code === "string" && Object.prototype.hasOwnProperty.call(SERVER_MESSAGES["zh-CN"], code);
}

/** One problem of an error answer ({code, params, message}) as text in ``lang``. */
export function serverText(item, lang = getLanguage()) {
  if (lang !== "zh-CN") return String((item && item.message) || "");  // the server's English
  if (item && knownCode(item.code)) return render(item.code, item.params || {}, lang);
  const message = String((item && item.message) || "");
  return (SERVER_WORDING[lang] || SERVER_WORDING.en).replace("{message}", message);
}
