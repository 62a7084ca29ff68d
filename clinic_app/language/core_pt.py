"""European Portuguese for the sentences of the Qt-free core, keyed by their English template.

Errors (domain.errors.ClinicError) and progress messages (domain.task.TaskContext) are raised
and sent as an English template with fields; the window translates them through this table
(clinic_app.language.translate), filling the same fields. Grouped by the module that says
them; tests/test_core_sentences.py checks that every template in the source is here with
the same fields. Portuguese of Portugal (Acordo Ortográfico de 1990), «» quotes.
"""

from __future__ import annotations

PT: dict[str, str] = {
    # --- domain/camera_kinds.py ------------------------------------------------------------------
    'Unknown camera kind {name!r}; choose one of {camera_kinds}.':
        'Tipo de câmara desconhecido {name!r}; escolha um de {camera_kinds}.',
    # --- domain/sentence.py ----------------------------------------------------------------------
    '{first}; {rest}':
        '{first}; {rest}',
    # --- domain/ids.py ---------------------------------------------------------------------------
    'This {what} has not been saved yet.':
        'Este registo ({what}) ainda não foi guardado.',
    'The {what} {cleaned} is out of range: ids are whole numbers from 1 to {max_id}. No record has it.':
        'O número de {what} {cleaned} está fora do intervalo: os números são inteiros de 1 a {max_id}. Nenhum registo o tem.',
    'The {what} {text!r} is not a number; give the number shown in the list (e.g. 12).':
        'O número de {what} {text!r} não é um número; indique o número mostrado na lista (por exemplo, 12).',
    # --- domain/patients.py ----------------------------------------------------------------------
    'A height of {h:g} m is outside the accepted {min_height_m:.2f}-{max_height_m:.2f} m{hint}; {advice}.':
        'Uma altura de {h:g} m está fora do intervalo aceite de {min_height_m:.2f} a {max_height_m:.2f} m{hint}; {advice}.',
    'The height {value!r} is not a number; {advice}.':
        'A altura {value!r} não é um número; {advice}.',
    # --- domain/placement.py ---------------------------------------------------------------------
    'Unknown placement method {value!r}; choose one of {placementmethod}.':
        'Método de colocação desconhecido {value!r}; escolha um de {placementmethod}.',
    'A focal model comes from {focal_sources}, not {focal_source!r}.':
        'Um modelo focal vem de {focal_sources}, não de {focal_source!r}.',
    'The run recorded no placement method; process the recording again.':
        'O processamento não registou o método de colocação; processe a gravação novamente.',
    # --- domain/skeleton.py ----------------------------------------------------------------------
    "A person's role must be one of {names}, not {value!r}.":
        'O papel de uma pessoa tem de ser um de {names}, não {value!r}.',
    # --- geometry/anthropometry.py ---------------------------------------------------------------
    'A stature of {height_m:.2f} m cannot be fitted; enter the height in metres.':
        'Não é possível ajustar uma estatura de {height_m:.2f} m; introduza a altura em metros.',
    # --- geometry/conventions.py -----------------------------------------------------------------
    'A {conv_name} skeleton has {num_joints} joints, but this one has {shape}.':
        'Um esqueleto {conv_name} tem {num_joints} articulações, mas este tem {shape}.',
    "Unknown skeleton convention '{name}'.":
        'Convenção de esqueleto desconhecida «{name}».',
    "The joint '{name}' is not part of the {name2} skeleton.":
        'A articulação «{name}» não faz parte do esqueleto {name2}.',
    # --- geometry/floor.py -----------------------------------------------------------------------
    'The floor cannot be found: the feet were seen in too few places; use a longer part of the recording.':
        'Não é possível encontrar o chão: os pés foram vistos em poucos sítios; use uma parte mais longa da gravação.',
    # --- geometry/focal_fit.py -------------------------------------------------------------------
    'The focal model needs one height, one focal length and one depth per sample; got {size}, {size2} and {size3}.':
        'O modelo focal precisa de uma altura, uma distância focal e uma profundidade por amostra; recebeu {size}, {size2} e {size3}.',
    'The focal model needs people of at least two different heights; add calibration frames of a second person.':
        'O modelo focal precisa de pessoas com pelo menos duas alturas diferentes; acrescente imagens de calibração de uma segunda pessoa.',
    "Unknown RANSAC loss '{loss}'; use 'weighted' or 'plain'.":
        'Perda RANSAC desconhecida «{loss}»; use «weighted» ou «plain».',
    "The camera's focal length must be a positive number of pixels, not {focal_px_camera}.":
        'A distância focal da câmara tem de ser um número positivo de píxeis, não {focal_px_camera}.',
    'The body stature of the pose model must be a plausible height in metres, not {body_stature_m}.':
        'A estatura do corpo do modelo de pose tem de ser uma altura plausível em metros, não {body_stature_m}.',
    'mu must be a positive number, not {mu}.':
        'mu tem de ser um número positivo, não {mu}.',
    'A calibration sample has no {name} (NaN); remove it and fit again.':
        'Uma amostra de calibração não tem {name} (NaN); remova-a e ajuste novamente.',
    'Every calibration sample needs a positive {name}; sample {np} has {arr:g}.':
        'Cada amostra de calibração precisa de {name} positivo; a amostra {np} tem {arr:g}.',
    'The RANSAC threshold must be a positive number of pixels, not {threshold_px}.':
        'O limiar do RANSAC tem de ser um número positivo de píxeis, não {threshold_px}.',
    # --- geometry/placement.py -------------------------------------------------------------------
    'Placement needs one height (or None) per person: {people} people, {heights_m} heights.':
        'A colocação precisa de uma altura (ou None) por pessoa: {people} pessoas, {heights_m} alturas.',
    'The CRMH depth factor mu must be positive, not {mu}.':
        'O fator de profundidade mu do CRMH tem de ser positivo, não {mu}.',
    "{value} placement needs the camera's intrinsics; calibrate the camera (checkerboard) or enter its factory values first.":
        'A colocação {value} precisa dos parâmetros intrínsecos da câmara; calibre a câmara (tabuleiro de xadrez) ou introduza primeiro os valores de fábrica.',
    "The camera's focal lengths must be positive pixels.":
        'As distâncias focais da câmara têm de ser píxeis positivos.',
    "Unknown placement method '{method}'; choose one of {placementmethod}.":
        'Método de colocação desconhecido «{method}»; escolha um de {placementmethod}.',
    'CRMH placement needs one focal length in pixels (calibrate it with a person standing at a known distance, or choose crmh-p with a focal model).':
        'A colocação CRMH precisa de uma distância focal em píxeis (calibre-a com uma pessoa de pé a uma distância conhecida, ou escolha crmh-p com um modelo focal).',
    "CRMH-p placement needs a focal model; fit one from calibration frames or use the paper's model.":
        'A colocação CRMH-p precisa de um modelo focal; ajuste um a partir de imagens de calibração ou use o modelo do artigo.',
    "The camera's focal length for crmh-p must be a positive number of pixels.":
        'A distância focal da câmara para crmh-p tem de ser um número positivo de píxeis.',
    # --- geometry/self_calibration.py ------------------------------------------------------------
    'Only {obs} frames show a person of known height standing upright with both feet in view; at least {min_observations} are needed to calibrate the camera from the people. Record people standing and walking, or calibrate with a checkerboard.':
        'Só {obs} imagens mostram uma pessoa de altura conhecida de pé, direita, com os dois pés visíveis; são precisas pelo menos {min_observations} para calibrar a câmara a partir das pessoas. Grave as pessoas de pé e a andar, ou calibre com um tabuleiro de xadrez.',
    "The people's heights do not fit one plausible camera (focal length {f:.0f} px, {height:.2f} m above the floor, tilted {pitch:.0f}°, rolled {roll:.0f}°). Check that the child and the therapist have the right roles and heights, or calibrate the camera with a checkerboard.":
        'As alturas das pessoas não correspondem a uma câmara plausível (distância focal {f:.0f} px, {height:.2f} m acima do chão, inclinada {pitch:.0f}°, rodada {roll:.0f}°). Verifique se a criança e o terapeuta têm os papéis e as alturas certos, ou calibre a câmara com um tabuleiro de xadrez.',
    # --- geometry/stature.py ---------------------------------------------------------------------
    'The stature ratio cannot be fitted: no frame has both legs, hips, shoulders and head.':
        'Não é possível ajustar a razão de estatura: nenhuma imagem tem as duas pernas, as ancas, os ombros e a cabeça.',
    # --- geometry/tilt.py ------------------------------------------------------------------------
    'The tilt correction needs {what} spread over at least 5 cm of depth; use frames where the person walks towards or away from the camera.':
        'A correção da inclinação precisa de {what} distribuídos por pelo menos 5 cm de profundidade; use imagens em que a pessoa se aproxima ou se afasta da câmara.',
    'The tilt correction needs the same joints in the estimate and the reference.':
        'A correção da inclinação precisa das mesmas articulações na estimativa e na referência.',
    # --- gui/patients_controller.py --------------------------------------------------------------
    'Choose a person first; a height belongs to a person.':
        'Escolha primeiro uma pessoa; uma altura pertence a uma pessoa.',
    # --- io/azure_kinect.py ----------------------------------------------------------------------
    "{p_name} is not Azure Kinect Body Tracking JSON (no 'frames' list).":
        '{p_name} não é JSON do Azure Kinect Body Tracking (não tem a lista «frames»).',
    '{p_name}: its joint names are not the 32 of Azure Kinect Body Tracking.':
        '{p_name}: os nomes das articulações não são os 32 do Azure Kinect Body Tracking.',
    '{p_name} holds no frames.':
        '{p_name} não contém imagens.',
    'The Azure Kinect recording holds no body.':
        'A gravação do Azure Kinect não contém nenhum corpo.',
    'The Azure Kinect file {p} cannot be read: {strerror}.':
        'Não é possível ler o ficheiro do Azure Kinect {p}: {strerror}.',
    '{p_name} is not complete JSON (line {lineno}, column {colno}: {msg}); it may be cut short: export it again.':
        '{p_name} não é JSON completo (linha {lineno}, coluna {colno}: {msg}); pode estar cortado: exporte-o novamente.',
    '{p_name}, frame {k}: a body lacks its id or 32 joint positions ({exc}).':
        '{p_name}, imagem {k}: falta a um corpo o identificador ou as 32 posições das articulações ({exc}).',
    # --- io/bvh.py -------------------------------------------------------------------------------
    '{p_name} is not a BVH file (it does not start with HIERARCHY).':
        '{p_name} não é um ficheiro BVH (não começa por HIERARCHY).',
    '{p_name} has no joints with motion channels.':
        '{p_name} não tem articulações com canais de movimento.',
    '{p_name} is truncated: it declares {n_frames} frames but holds {shape} (last line {value}); export it again.':
        '{p_name} está truncado: declara {n_frames} imagens mas contém {shape} (última linha {value}); exporte-o novamente.',
    'The motion file {p} cannot be read: {strerror}.':
        'Não é possível ler o ficheiro de movimento {p}: {strerror}.',
    '{p_name} is not a valid BVH file: line {line_no} cannot be read.':
        '{p_name} não é um ficheiro BVH válido: não é possível ler a linha {line_no}.',
    '{p_name}, line {number} (frame {frame}): {row} values where the hierarchy declares {n_channels} channels; the file is damaged or cut short.':
        '{p_name}, linha {number} (imagem {frame}): {row} valores onde a hierarquia declara {n_channels} canais; o ficheiro está danificado ou cortado.',
    '{p_name} has motion rows of unequal length.':
        '{p_name} tem linhas de movimento de comprimentos diferentes.',
    '{p_name}, line {bad}: a motion value is not a number.':
        '{p_name}, linha {bad}: um valor de movimento não é um número.',
    # --- io/bvh_write.py -------------------------------------------------------------------------
    'A BVH needs (frames, {common_joints} joints, 3) points; got {shape}.':
        'Um BVH precisa de pontos (imagens, {common_joints} articulações, 3); recebeu {shape}.',
    'A BVH needs a positive frame rate.':
        'Um BVH precisa de uma frequência de imagem positiva.',
    "The person's {common_joints} was never reconstructed, so no BVH skeleton can be built.":
        'A articulação {common_joints} da pessoa nunca foi reconstruída, pelo que não é possível construir um esqueleto BVH.',
    # --- io/c3d.py -------------------------------------------------------------------------------
    '{p_name} is not a C3D file (its 512-byte header is missing).':
        '{p_name} não é um ficheiro C3D (falta o cabeçalho de 512 bytes).',
    '{p_name} is cut short before its parameters; export it again.':
        '{p_name} está cortado antes dos parâmetros; exporte-o novamente.',
    '{p_name} is cut short: its header announces {frames} frames of {points} points ({need} bytes) but the file has {size} bytes; export it again.':
        '{p_name} está cortado: o cabeçalho anuncia {frames} imagens de {points} pontos ({need} bytes), mas o ficheiro tem {size} bytes; exporte-o novamente.',
    'The C3D file {p} does not exist.':
        'O ficheiro C3D {p} não existe.',
    '{p_name}: unknown C3D point units {units!r} (expected mm, cm or m).':
        '{p_name}: unidades de ponto C3D desconhecidas {units!r} (esperava-se mm, cm ou m).',
    '{p_name}: {labels} point labels but data for {shape}.':
        '{p_name}: {labels} etiquetas de pontos, mas dados para {shape}.',
    'A C3D needs (frames, {markers} markers, 3) points; got {shape}.':
        'Um C3D precisa de pontos (imagens, {markers} marcadores, 3); recebeu {shape}.',
    'A C3D needs a positive frame rate.':
        'Um C3D precisa de uma frequência de imagem positiva.',
    '{p_name} is not a readable C3D file (it may be cut short or of another format).':
        '{p_name} não é um ficheiro C3D legível (pode estar cortado ou ser de outro formato).',
    '{p_name}: the C3D file lacks its POINT labels, rate or data.':
        '{p_name}: faltam ao ficheiro C3D as etiquetas POINT, a frequência ou os dados.',
    # --- io/decoding.py --------------------------------------------------------------------------
    "Unknown video decoder {decoder!r}; use 'pyav' or 'opencv'.":
        'Descodificador de vídeo desconhecido {decoder!r}; use «pyav» ou «opencv».',
    # --- io/kinect_v2.py -------------------------------------------------------------------------
    '{p_name} holds no Kinect body frames.':
        '{p_name} não contém imagens de corpos do Kinect.',
    '{p_name} has timestamps that go backwards; it is not one recording.':
        '{p_name} tem marcas de tempo que andam para trás; não é uma única gravação.',
    '{p_name} has tracking states other than 0, 1 and 2.':
        '{p_name} tem estados de seguimento diferentes de 0, 1 e 2.',
    'The Kinect file {p} cannot be read: {strerror}.':
        'Não é possível ler o ficheiro do Kinect {p}: {strerror}.',
    '{p_name} line {line_no} has {row} fields, but a Kinect v2 body frame has {width} (a timestamp and 25 joints of x, y, z, state).':
        '{p_name}, linha {line_no}: tem {row} campos, mas uma imagem de corpo do Kinect v2 tem {width} (uma marca de tempo e 25 articulações com x, y, z e estado).',
    '{p_name} line {line_no} holds text where a number belongs.':
        '{p_name}, linha {line_no}: contém texto onde devia estar um número.',
    # --- io/meshes.py ----------------------------------------------------------------------------
    'A mesh is written as .ply or .obj, not {kind}; choose another file name.':
        'Uma malha é gravada como .ply ou .obj, não {kind}; escolha outro nome de ficheiro.',
    'There is no body to write: nobody was found in that frame.':
        'Não há corpo para gravar: não foi encontrado ninguém nessa imagem.',
    'open3d could not write the mesh as {suffix}.':
        'O open3d não conseguiu gravar a malha como {suffix}.',
    # --- io/optitrack.py -------------------------------------------------------------------------
    "{p_name} is not an OptiTrack Motive CSV export (no 'Format Version').":
        '{p_name} não é uma exportação CSV do OptiTrack Motive (não tem «Format Version»).',
    '{p_name} is Motive CSV format {meta}; clinic_app reads 1.2x.':
        '{p_name} está no formato CSV do Motive {meta}; o clinic_app lê 1.2x.',
    "{p_name} uses length units '{meta}', which are unknown.":
        '{p_name} usa unidades de comprimento «{meta}», que são desconhecidas.',
    'The take has no track named {missing}.':
        'A captura não tem nenhuma trajetória chamada {missing}.',
    'The OptiTrack file {p} cannot be read: {strerror}.':
        'Não é possível ler o ficheiro do OptiTrack {p}: {strerror}.',
    "{p_name} has no 'Frame,Time,...' header row.":
        '{p_name} não tem a linha de cabeçalho «Frame,Time,...».',
    '{p_name} frame row {k} has more columns than the header.':
        '{p_name}: a linha de imagem {k} tem mais colunas do que o cabeçalho.',
    "{p_name} frame row {k} holds text '{cell}' where a number belongs.":
        '{p_name}: a linha de imagem {k} contém o texto «{cell}» onde devia estar um número.',
    # --- io/outputs.py ---------------------------------------------------------------------------
    'Writing{where} failed ({value}); nothing half-written was kept.':
        'A escrita{where} falhou ({value}); nada ficou escrito a meio.',
    'No file name was given for {what}; give one such as {example}.':
        'Não foi indicado nenhum nome de ficheiro para {what}; indique um como {example}.',
    'The file name for {what} contains a NUL character; type it again.':
        'O nome de ficheiro para {what} contém um carácter NUL; escreva-o novamente.',
    '{target} is a folder; give a file name for {what}, such as {target2}.':
        '{target} é uma pasta; indique um nome de ficheiro para {what}, como {target2}.',
    '{target} is a device, a pipe or a socket, not a file; give a file name for {what}, such as {example}.':
        '{target} é um dispositivo, um pipe ou um socket, não um ficheiro; indique um nome de ficheiro para {what}, como {example}.',
    '{target} already exists; choose a new file name, or add --overwrite to replace it.':
        '{target} já existe; escolha um novo nome de ficheiro ou acrescente --overwrite para o substituir.',
    'The folder {parent} does not exist; create it first or choose another place for {what}.':
        'A pasta {parent} não existe; crie-a primeiro ou escolha outro local para {what}.',
    'The file name {target_name}... for {what} is too long for this disk; choose a shorter one.':
        'O nome de ficheiro {target_name}... para {what} é demasiado longo para este disco; escolha um mais curto.',
    'You may not write in the folder {folder}; choose another place for {what}.':
        'Não tem permissão para escrever na pasta {folder}; escolha outro local para {what}.',
    'The disk is full: writing{where} stopped and nothing half-written was kept. Free some space and run the same command again.':
        'O disco está cheio: a escrita{where} parou e nada ficou escrito a meio. Liberte algum espaço e execute novamente o mesmo comando.',
    'You may not write{where}; choose another place or ask for write permission.':
        'Não tem permissão para escrever{where}; escolha outro local ou peça permissão de escrita.',
    'The disk of{where} is read-only; choose another place.':
        'O disco de{where} é só de leitura; escolha outro local.',
    'The file name of{where} is too long for this disk; choose a shorter one.':
        'O nome de ficheiro de{where} é demasiado longo para este disco; escolha um mais curto.',
    '{where} is not a place a file can be written (a folder, or a folder that does not exist); choose a file name in an existing folder.':
        '{where} não é um local onde se possa escrever um ficheiro (uma pasta, ou uma pasta que não existe); escolha um nome de ficheiro numa pasta existente.',
    '{target} cannot be used for {what}: {exc}.':
        'Não é possível usar {target} para {what}: {exc}.',
    '{target} cannot be used for {what}: {strerror}.':
        'Não é possível usar {target} para {what}: {strerror}.',
    '{target} is {words}; writing {what} there would destroy it. Choose another file name.':
        '{target} é {words}; escrever {what} aí destruí-lo-ia. Escolha outro nome de ficheiro.',
    '{parent} is not a folder; choose a file in a folder for {what}.':
        '{parent} não é uma pasta; escolha um ficheiro numa pasta para {what}.',
    # --- io/pose2sim_calibration.py --------------------------------------------------------------
    "{p_name} describes no camera (no table with a 'matrix').":
        '{p_name} não descreve nenhuma câmara (não tem nenhuma tabela com «matrix»).',
    '{p_name} is far too large for a Pose2Sim calibration.toml (a video?); choose the calibration file.':
        '{p_name} é demasiado grande para um calibration.toml do Pose2Sim (um vídeo?); escolha o ficheiro de calibração.',
    'The calibration file {p} cannot be read: {strerror}.':
        'Não é possível ler o ficheiro de calibração {p}: {strerror}.',
    '{p_name} is not a text file (a video or a picture?); choose the Pose2Sim calibration.toml.':
        '{p_name} não é um ficheiro de texto (um vídeo ou uma imagem?); escolha o calibration.toml do Pose2Sim.',
    '{p_name} is not a valid TOML calibration file: {exc}.':
        '{p_name} não é um ficheiro de calibração TOML válido: {exc}.',
    '{p_name}: camera [{key}] is a fisheye lens, which is not supported.':
        '{p_name}: a câmara [{key}] tem uma lente olho de peixe, que não é suportada.',
    '{p_name}: camera [{key}] lacks a usable size, matrix, rotation or translation.':
        '{p_name}: à câmara [{key}] falta um tamanho, uma matriz, uma rotação ou uma translação utilizáveis.',
    # --- io/trc.py -------------------------------------------------------------------------------
    "{p_name} is not a TRC file (it should start with 'PathFileType').":
        '{p_name} não é um ficheiro TRC (devia começar por «PathFileType»).',
    '{p_name}: unknown TRC units {units!r} (expected m, cm or mm).':
        '{p_name}: unidades TRC desconhecidas {units!r} (esperava-se m, cm ou mm).',
    '{p_name}: the header states {n_markers} markers but names {names}.':
        '{p_name}: o cabeçalho indica {n_markers} marcadores, mas nomeia {names}.',
    '{p_name} holds {rows} frames of the {stated} its header states (last line {number}); the file looks cut short: export it again.':
        '{p_name} contém {rows} das {stated} imagens que o cabeçalho indica (última linha {number}); o ficheiro parece cortado: exporte-o novamente.',
    'A TRC needs (frames, {m} markers, 3) points; got {shape}.':
        'Um TRC precisa de pontos (imagens, {m} marcadores, 3); recebeu {shape}.',
    'A TRC needs a positive frame rate.':
        'Um TRC precisa de uma frequência de imagem positiva.',
    'The TRC file {p} cannot be read: {strerror}.':
        'Não é possível ler o ficheiro TRC {p}: {strerror}.',
    '{p_name}: the TRC header lacks a usable DataRate or NumMarkers.':
        '{p_name}: falta ao cabeçalho TRC um DataRate ou NumMarkers utilizável.',
    'The TRC file has no marker {name!r}; it has: {markers}.':
        'O ficheiro TRC não tem o marcador {name!r}; tem: {markers}.',
    '{p_name}, line {number}: a value is not a number.':
        '{p_name}, linha {number}: um valor não é um número.',
    # --- io/video.py -----------------------------------------------------------------------------
    'The recording {p} does not exist; check the file name and folder.':
        'A gravação {p} não existe; verifique o nome do ficheiro e a pasta.',
    '{p} is a folder, not a recording file.':
        '{p} é uma pasta, não um ficheiro de gravação.',
    'The recording {p} cannot be read: permission denied.':
        'Não é possível ler a gravação {p}: permissão negada.',
    'The recording {p} is empty (0 bytes).':
        'A gravação {p} está vazia (0 bytes).',
    '{p_name} does not state a usable frame rate ({fps:g} fps).':
        '{p_name} não indica uma frequência de imagem utilizável ({fps:g} fps).',
    '{p_name} does not state how many frames it holds.':
        '{p_name} não indica quantas imagens contém.',
    '{name} is damaged: only {count} of its {frame_count} frames can be read (at least {min_readable_share:.0%} are needed). Export or copy the recording again from the camera; nothing was imported.':
        '{name} está danificado: só é possível ler {count} das suas {frame_count} imagens (são precisas pelo menos {min_readable_share:.0%}). Exporte ou copie novamente a gravação a partir da câmara; nada foi importado.',
    '{name} is damaged: {count} of its {frame_count} frames can be read; only those {count} frames are imported.':
        '{name} está danificado: é possível ler {count} das suas {frame_count} imagens; só essas {count} imagens são importadas.',
    'The recording {path} cannot be read: {strerror}.':
        'Não é possível ler a gravação {path}: {strerror}.',
    '{p_name} is not a video this application can read (expected e.g. .mp4 or .avi).':
        '{p_name} não é um vídeo que esta aplicação consiga ler (esperava-se, por exemplo, .mp4 ou .avi).',
    '{p_name} opens but holds no readable video frame.':
        '{p_name} abre, mas não contém nenhuma imagem de vídeo legível.',
    # --- metrics/joints.py -----------------------------------------------------------------------
    'The {conv_name} skeleton has no {name}, which the motor-skill measures need.':
        'O esqueleto {conv_name} não tem {name}, de que as medidas motoras precisam.',
    # --- metrics/session_measures.py -------------------------------------------------------------
    "The {role}'s tracks of this run use different skeletons ({conventions}); process the recording again with one backend.":
        'As pessoas com o papel {role} neste processamento usam esqueletos diferentes ({conventions}); processe a gravação novamente com um só modelo de pose.',
    # --- metrics/validation.py -------------------------------------------------------------------
    'Skeletons to compare must have the same frames and joints; got {shape} and {shape2}.':
        'Os esqueletos a comparar têm de ter as mesmas imagens e articulações; recebeu {shape} e {shape2}.',
    'No reference frame shows both people; the share cannot be computed.':
        'Nenhuma imagem de referência mostra as duas pessoas; não é possível calcular a percentagem.',
    'The neck point is not inside the person mask.':
        'O ponto do pescoço não está dentro da máscara da pessoa.',
    'Masks to compare must be the same size; got {shape} and {shape2}.':
        'As máscaras a comparar têm de ter o mesmo tamanho; recebeu {shape} e {shape2}.',
    # --- persistence/backup.py -------------------------------------------------------------------
    "Backups from clinic-app work for the SQLite database file; for PostgreSQL use the server's own tools (pg_dump).":
        'As cópias de segurança do clinic-app funcionam para o ficheiro da base de dados SQLite; para PostgreSQL use as ferramentas do próprio servidor (pg_dump).',
    'The backup {source} does not exist (or is not a file). Nothing was changed.':
        'A cópia de segurança {source} não existe (ou não é um ficheiro). Nada foi alterado.',
    "{name} is damaged (it fails SQLite's integrity check); it cannot be restored. Nothing was changed.":
        '{name} está danificado (falha a verificação de integridade do SQLite); não é possível restaurá-lo. Nada foi alterado.',
    '{name} is not a clinic database backup (missing: {value}). Nothing was changed.':
        '{name} não é uma cópia de segurança de uma base de dados clínica (falta: {value}). Nada foi alterado.',
    '{name} was written by a newer version of clinic_app (schema {revisions}); install that version or newer to restore it. Nothing was changed.':
        '{name} foi escrito por uma versão mais recente do clinic_app (esquema {revisions}); instale essa versão ou uma mais recente para o restaurar. Nada foi alterado.',
    'That backup is the clinic database itself; nothing was changed.':
        'Essa cópia de segurança é a própria base de dados clínica; nada foi alterado.',
    'The backup to {dest} failed: {exc}.':
        'A cópia de segurança para {dest} falhou: {exc}.',
    '{name} is not a clinic database backup (not a readable SQLite file). Nothing was changed.':
        '{name} não é uma cópia de segurança de uma base de dados clínica (não é um ficheiro SQLite legível). Nada foi alterado.',
    'The database could not be copied to {dest} before it is replaced; nothing was changed: {exc}.':
        'Não foi possível copiar a base de dados para {dest} antes de ser substituída; nada foi alterado: {exc}.',
    'The restore failed: {exc}.{where}':
        'O restauro falhou: {exc}.{where}',
    'The backup of {source} failed its integrity check; nothing was written.':
        'A cópia de segurança de {source} falhou a verificação de integridade; nada foi escrito.',
    # --- persistence/bodies.py -------------------------------------------------------------------
    "Track {track_id}'s body parameters have shape {shape}, not ({n_frames}, {row}); nothing was stored.":
        'Os parâmetros do corpo da pessoa {track_id} têm a forma {shape}, não ({n_frames}, {row}); nada foi guardado.',
    'A stored body payload has the wrong size; process the recording again to rebuild its meshes.':
        'Um corpo guardado tem o tamanho errado; processe a gravação novamente para reconstruir as suas malhas.',
    'A stored body payload is damaged; process the recording again to rebuild its meshes.':
        'Um corpo guardado está danificado; processe a gravação novamente para reconstruir as suas malhas.',
    # --- persistence/claims.py -------------------------------------------------------------------
    'There is no recording {recording_id}; import it first.':
        'Não existe a gravação {recording_id}; importe-a primeiro.',
    # --- persistence/database.py -----------------------------------------------------------------
    'The clinic database {display_url} may be read but not written (the file or its folder is read-only, or marked immutable); nothing was changed. Make it writable again (its permissions, or `chattr -i` on Linux), or open a copy.':
        'A base de dados clínica {display_url} pode ser lida, mas não escrita (o ficheiro ou a sua pasta são só de leitura, ou estão marcados como imutáveis); nada foi alterado. Volte a torná-la gravável (as suas permissões, ou `chattr -i` em Linux) ou abra uma cópia.',
    'The disk holding the clinic database is full: nothing of this change was kept. Free some space and run the same command again.':
        'O disco da base de dados clínica está cheio: nada desta alteração foi guardado. Liberte algum espaço e execute novamente o mesmo comando.',
    '{file} is a folder; the clinic database is a file. Give a file name such as clinic.sqlite3.':
        '{file} é uma pasta; a base de dados clínica é um ficheiro. Indique um nome de ficheiro como clinic.sqlite3.',
    'The database {file} cannot be created there: {strerror}. Choose a folder you may write to.':
        'Não é possível criar a base de dados {file} aí: {strerror}. Escolha uma pasta onde possa escrever.',
    'The database address {url!r} is not a valid SQLAlchemy URL or file path.':
        'O endereço da base de dados {url!r} não é um URL SQLAlchemy nem um caminho de ficheiro válido.',
    'The database driver for {parsed} is not installed or the URL is wrong; for PostgreSQL use postgresql+psycopg://user:password@host/dbname.':
        'O controlador da base de dados para {parsed} não está instalado ou o URL está errado; para PostgreSQL use postgresql+psycopg://utilizador:palavra-passe@servidor/nome_da_base.',
    'The database {display_url} cannot be opened; check that the file or server is reachable and that you may write to it.':
        'Não é possível abrir a base de dados {display_url}; verifique se o ficheiro ou o servidor estão acessíveis e se tem permissão para escrever.',
    '{display_url} is not a clinic database this application can read; choose the clinic database file, or a new file name to start an empty one.':
        '{display_url} não é uma base de dados clínica que esta aplicação consiga ler; escolha o ficheiro da base de dados clínica, ou um novo nome de ficheiro para começar uma vazia.',
    'A value is too long or too large for the clinic database (for example text longer than its field, a number beyond 2,147,483,647, or a NUL character); nothing was stored. Check what you typed.':
        'Um valor é demasiado longo ou demasiado grande para a base de dados clínica (por exemplo, um texto mais longo do que o seu campo, um número acima de 2 147 483 647, ou um carácter NUL); nada foi guardado. Verifique o que escreveu.',
    # --- persistence/measures_store.py -----------------------------------------------------------
    'A stored-measures key is {key_length} characters, not {key}.':
        'Uma chave de medidas guardadas tem {key_length} caracteres, não {key}.',
    'Measures can be stored only as plain JSON data; nothing was stored.':
        'As medidas só podem ser guardadas como dados JSON simples; nada foi guardado.',
    'The measures of run {run_id} could not be stored; nothing was changed.':
        'Não foi possível guardar as medidas do processamento {run_id}; nada foi alterado.',
    'There is no processing run {run_id}; its measures were not stored.':
        'Não existe o processamento {run_id}; as suas medidas não foram guardadas.',
    # --- persistence/migrate.py ------------------------------------------------------------------
    'This clinic database was written by a newer version of clinic_app (schema {rev}); install that version or newer to open it. Nothing was changed.':
        'Esta base de dados clínica foi escrita por uma versão mais recente do clinic_app (esquema {rev}); instale essa versão ou uma mais recente para a abrir. Nada foi alterado.',
    'The database upgrade would leave records pointing at nothing; it was undone and the database is as it was.':
        'A atualização da base de dados deixaria registos a apontar para nada; foi desfeita e a base de dados ficou como estava.',
    # --- persistence/records.py ------------------------------------------------------------------
    'A patient with code {code!r} already exists.':
        'Já existe um paciente com o código {code!r}.',
    'This recording file (same content, sha256) was already imported.':
        'Este ficheiro de gravação (mesmo conteúdo, sha256) já foi importado.',
    'A camera named {camera_name!r} already exists.':
        'Já existe uma câmara chamada {camera_name!r}.',
    'There is no patient with code {code!r}; see `clinic-app patients list`.':
        'Não existe nenhum paciente com o código {code!r}; consulte `clinic-app patients list`.',
    'There is no height record {height_id}.':
        'Não existe o registo de altura {height_id}.',
    'There is no therapy session {session_id}; see `clinic-app sessions list`.':
        'Não existe a sessão de terapia {session_id}; consulte `clinic-app sessions list`.',
    'There is no recording {recording_id}; see `clinic-app recordings list`.':
        'Não existe a gravação {recording_id}; consulte `clinic-app recordings list`.',
    'There is no camera {camera_id}.':
        'Não existe a câmara {camera_id}.',
    'There is no recording {recording_id}.':
        'Não existe a gravação {recording_id}.',
    '{row_code} takes part in {count} session(s) as the {role}; their role cannot become {new_role} while those sessions exist. If the role was entered wrongly, register the person again under a new code with the right role.':
        '{row_code} participa em {count} sessão(ões) como {role}; o seu papel não pode passar a {new_role} enquanto essas sessões existirem. Se o papel foi introduzido por engano, registe a pessoa novamente com um novo código e o papel certo.',
    # --- persistence/references.py ---------------------------------------------------------------
    'A stored reference claims {frames} frames of {joints} joints, which this application does not read; import it again.':
        'Uma referência guardada indica {frames} imagens de {joints} articulações, que esta aplicação não lê; importe-a novamente.',
    'A stored reference is damaged (its size does not match); delete it and import it again.':
        'Uma referência guardada está danificada (o seu tamanho não corresponde); apague-a e importe-a novamente.',
    'A stored reference is damaged; delete it and import it again.':
        'Uma referência guardada está danificada; apague-a e importe-a novamente.',
    'There is no stored reference {reference_id}; see `clinic-app references list`.':
        'Não existe a referência guardada {reference_id}; consulte `clinic-app references list`.',
    # --- persistence/runs.py ---------------------------------------------------------------------
    'There is no processing run {run_id}.':
        'Não existe o processamento {run_id}.',
    'Processing parameters must be plain numbers, text, lists or mappings.':
        'Os parâmetros de processamento têm de ser números, texto, listas ou mapeamentos simples.',
    'The processing resume state must be plain JSON data; nothing was stored.':
        'O estado de retoma do processamento tem de ser dados JSON simples; nada foi guardado.',
    # --- persistence/skeletons.py ----------------------------------------------------------------
    "Track {track_id}'s frames must rise strictly within [{frame_start}, {frame_stop}); nothing was stored.":
        'As imagens da pessoa {track_id} têm de ser estritamente crescentes dentro de [{frame_start}, {frame_stop}); nada foi guardado.',
    'Track role must be one of {track_roles}, not {role!r}.':
        'O papel da pessoa tem de ser um de {track_roles}, não {role!r}.',
    "Track {track_id}'s skeleton chunk is malformed: {exc}; nothing was stored.":
        'O bloco de esqueleto da pessoa {track_id} está mal formado: {exc}; nada foi guardado.',
    'A chunk must cover at least one frame ({frame_start}..{frame_stop}).':
        'Um bloco tem de abranger pelo menos uma imagem ({frame_start}..{frame_stop}).',
    'A chunk of frames {frame_start}..{frame_stop} needs {frame_stop2} frame times, not {size}.':
        'Um bloco das imagens {frame_start}..{frame_stop} precisa de {frame_stop2} tempos de imagem, não {size}.',
    "A person's role must be one of {track_roles}.":
        'O papel de uma pessoa tem de ser um de {track_roles}.',
    'Run {run_id} has no tracked person {track_id}.':
        'O processamento {run_id} não tem a pessoa seguida {track_id}.',
    'Run {run_id} has {frames_done} frames stored, so the next chunk must start there, not at frame {frame_start}; nothing was stored.':
        'O processamento {run_id} tem {frames_done} imagens guardadas, pelo que o bloco seguinte tem de começar aí, não na imagem {frame_start}; nada foi guardado.',
    'The stored skeletons of run {run_id}, person {track_id} are damaged and cannot be read; process the recording again to replace them (the video itself is untouched).':
        'Os esqueletos guardados do processamento {run_id}, pessoa {track_id}, estão danificados e não podem ser lidos; processe a gravação novamente para os substituir (o próprio vídeo não foi tocado).',
    'Run {run_id} has no track {track_id}.':
        'O processamento {run_id} não tem a pessoa {track_id}.',
    'Track role must be one of {track_roles}.':
        'O papel da pessoa tem de ser um de {track_roles}.',
    'Track {track_id} was stored as {convention} with {joint_count} joints; this chunk has {convention2} with {n_joints}. Nothing was stored.':
        'A pessoa {track_id} foi guardada como {convention} com {joint_count} articulações; este bloco tem {convention2} com {n_joints}. Nada foi guardado.',
    # --- pose/blazepose/backend.py ---------------------------------------------------------------
    'detect_interval must be 1 or more frames, not {detect_interval}.':
        'detect_interval tem de ser 1 ou mais imagens, não {detect_interval}.',
    'max_people must be 1 or more, not {max_people}.':
        'max_people tem de ser 1 ou mais, não {max_people}.',
    'tile_interval must be 1 or more frames, not {tile_interval}.':
        'tile_interval tem de ser 1 ou mais imagens, não {tile_interval}.',
    "The smallest expected person must be a share of the frame's height between 0 and 1, not {min_person_fraction}.":
        'A menor pessoa esperada tem de ser uma fração da altura da imagem entre 0 e 1, não {min_person_fraction}.',
    'The saved pose-tracking state comes from another version of the BlazePose backend; process the recording again from the start.':
        'O estado de seguimento de pose guardado vem de outra versão do modelo BlazePose; processe a gravação novamente desde o início.',
    'A video frame must be an 8-bit colour image (H x W x 3).':
        'Uma imagem de vídeo tem de ser uma imagem a cores de 8 bits (A x L x 3).',
    # --- pose/crmh/backend.py --------------------------------------------------------------------
    "The CRMH backend was asked to run on the GPU (cuda), but this computer's torch sees no CUDA device; choose device cpu.":
        'Foi pedido ao modelo CRMH que corresse na GPU (cuda), mas o torch deste computador não vê nenhum dispositivo CUDA; escolha o dispositivo cpu.',
    'Unknown device {device!r} for the CRMH backend; choose cpu, cuda or auto.':
        'Dispositivo desconhecido {device!r} para o modelo CRMH; escolha cpu, cuda ou auto.',
    'The number of people to follow must be 1 to 100.':
        'O número de pessoas a seguir tem de ser de 1 a 100.',
    'The CRMH detection threshold must be between 0 and 1.':
        'O limiar de deteção do CRMH tem de estar entre 0 e 1.',
    'The number of CRMH region proposals must be 1 to 5000.':
        'O número de propostas de regiões do CRMH tem de ser de 1 a 5000.',
    'The CRMH input size must be at least 64 px on each side.':
        'O tamanho de entrada do CRMH tem de ser de pelo menos 64 px de cada lado.',
    # --- pose/crmh/files.py ----------------------------------------------------------------------
    'The CRMH backend has no model file {name!r}; its files are {file_names}.':
        'O modelo CRMH não tem o ficheiro de modelo {name!r}; os seus ficheiros são {file_names}.',
    "{path_name} holds the body but not CRMH's regressors and mean parameters; make it again with `clinic-app models convert-smpl` and all four files.":
        '{path_name} contém o corpo, mas não os regressores nem os parâmetros médios do CRMH; crie-o novamente com `clinic-app models convert-smpl` e os quatro ficheiros.',
    'The CRMH backend cannot start: {states}. Choose the files in Settings (or put them in the model folder) and check them with `clinic-app models check --backend crmh`.':
        'O modelo CRMH não pode arrancar: {states}. Escolha os ficheiros nas Definições (ou coloque-os na pasta dos modelos) e verifique-os com `clinic-app models check --backend crmh`.',
    "the CRMH authors' repository ({url}, README: the data folder and the pretrained model)":
        'o repositório dos autores do CRMH ({url}, README: a pasta data e o modelo pré-treinado)',
    'the pretrained CRMH model from {source}, renamed {name}':
        'o modelo CRMH pré-treinado, com o nome {name} (fonte: {source})',
    'made by `clinic-app models convert-smpl` from {pkl} and the three files below':
        'criado por `clinic-app models convert-smpl` a partir de {pkl} e dos três ficheiros abaixo',
    "the neutral SMPL model from {url} (or SMPLify's {name}), renamed {name}":
        'o modelo SMPL neutro de {url} (ou o {name} do SMPLify), com o nome {name}',
    'it cannot be read ({reason})':
        'não pode ser lido ({reason})',
    'its sha256 {actual}... is not the {expected}... it had when it was chosen (replaced or damaged since); choose it again if the new file is the right one':
        'o seu sha256 {actual}... não é o {expected}... que tinha quando foi escolhido (substituído ou danificado desde então); escolha-o novamente se o novo ficheiro estiver correto',
    '{name} is missing at {path} (obtain it from {where})':
        '{name} não existe em {path} (onde o obter: {where})',
    '{name} is missing from {folder} (obtain it from {where})':
        '{name} não está em {folder} (onde o obter: {where})',
    '{name} cannot be used ({state}): {detail}':
        '{name} não pode ser usado ({state}): {detail}',
    # --- pose/crmh/network.py --------------------------------------------------------------------
    '{source} is not a CRMH checkpoint: it holds no state_dict of tensors. Use the checkpoint the CRMH authors publish.':
        '{source} não é um checkpoint do CRMH: não contém um state_dict de tensores. Use o checkpoint publicado pelos autores do CRMH.',
    "{source} is not the CRMH network's checkpoint: weights {parts}. Use the checkpoint the CRMH authors publish.":
        '{source} não é o checkpoint da rede CRMH: pesos {parts}. Use o checkpoint publicado pelos autores do CRMH.',
    'The CRMH checkpoint {path} does not exist.':
        'O checkpoint do CRMH {path} não existe.',
    '{path} cannot be read as a CRMH checkpoint (a torch file of tensors); use the checkpoint the CRMH authors publish.':
        'Não é possível ler {path} como checkpoint do CRMH (um ficheiro torch de tensores); use o checkpoint publicado pelos autores do CRMH.',
    # --- pose/crmh/smpl_files.py -----------------------------------------------------------------
    '{source} is not an SMPL model file this application can use: its {name} should be {what} but is {got}; use the neutral SMPL model from {smpl_source}.':
        '{source} não é um ficheiro de modelo SMPL que esta aplicação possa usar: {name} devia ser {what}, mas é {got}; use o modelo SMPL neutro de {smpl_source}.',
    '{source} is not an SMPL model file: it has no {missing}; use the neutral SMPL model from {smpl_source}.':
        '{source} não é um ficheiro de modelo SMPL: não tem {missing}; use o modelo SMPL neutro de {smpl_source}.',
    "{source}: the kinematic tree is not SMPL's (each joint's parent must come before it); use the neutral SMPL model from {smpl_source}.":
        '{source}: a árvore cinemática não é a do SMPL (o pai de cada articulação tem de vir antes dela); use o modelo SMPL neutro de {smpl_source}.',
    '{path} is not an SMPL model file: it holds no table of arrays.':
        '{path} não é um ficheiro de modelo SMPL: não contém nenhuma tabela de matrizes.',
    'The SMPL model file {path} does not exist; obtain it from {smpl_source}.':
        'O ficheiro de modelo SMPL {path} não existe; obtenha-o em {smpl_source}.',
    "{name} should be a ({rows}, {num_vertices}) joint regressor but its shape is {shape}; use the file CRMH's data folder provides.":
        '{name} devia ser um regressor de articulações ({rows}, {num_vertices}), mas a sua forma é {shape}; use o ficheiro fornecido pela pasta de dados do CRMH.',
    'The SMPL mean parameters should be a pose of 72 and a shape of 10 values, not {shape} and {shape2}.':
        'Os parâmetros médios do SMPL deviam ser uma pose de 72 e uma forma de 10 valores, não {shape} e {shape2}.',
    'A chumpy array in the SMPL file holds no data (`x`); the file is not a plain SMPL model. Use the model from {smpl_source}.':
        'Uma matriz chumpy no ficheiro SMPL não contém dados (`x`); o ficheiro não é um modelo SMPL simples. Use o modelo de {smpl_source}.',
    'The SMPL model file {path} cannot be read: {strerror}.':
        'Não é possível ler o ficheiro de modelo SMPL {path}: {strerror}.',
    '{path} is not an SMPL model file (.pkl) this application can read; use the neutral SMPL model from {smpl_source}.':
        '{path} não é um ficheiro de modelo SMPL (.pkl) que esta aplicação consiga ler; use o modelo SMPL neutro de {smpl_source}.',
    'The SMPL model file {path} cannot be read: {exc}.':
        'Não é possível ler o ficheiro de modelo SMPL {path}: {exc}.',
    '{path} is not an SMPL .npz this application can read (it holds Python objects or is not an .npz); give the official .pkl instead, or convert it with `clinic-app models convert-smpl`.':
        '{path} não é um .npz do SMPL que esta aplicação consiga ler (contém objetos Python ou não é um .npz); indique antes o .pkl oficial, ou converta-o com `clinic-app models convert-smpl`.',
    'The joint regressor {path} cannot be read as a .npy array.':
        'Não é possível ler o regressor de articulações {path} como matriz .npy.',
    '{path} is not the SMPL mean-parameter file (an HDF5 file with `pose` and `shape`).':
        '{path} não é o ficheiro de parâmetros médios do SMPL (um ficheiro HDF5 com `pose` e `shape`).',
    # --- pose/factory.py -------------------------------------------------------------------------
    'Unknown pose backend {name!r}; choose one of: {value}.':
        'Modelo de pose desconhecido {name!r}; escolha um de: {value}.',
    # --- pose/filtering.py -----------------------------------------------------------------------
    'The filter cut-off frequencies must be above 0 Hz.':
        'As frequências de corte do filtro têm de ser superiores a 0 Hz.',
    "The filter's speed coefficient (beta) cannot be negative.":
        'O coeficiente de velocidade do filtro (beta) não pode ser negativo.',
    'The longest gap to fill cannot be negative.':
        'A maior falha a preencher não pode ser negativa.',
    'Frame times must increase to filter a series.':
        'Os tempos das imagens têm de ser crescentes para filtrar uma série.',
    'The series has no usable frame rate; it cannot be filtered.':
        'A série não tem uma frequência de imagem utilizável; não pode ser filtrada.',
    'The saved filter state is from another version; process the recording again from the start.':
        'O estado do filtro guardado é de outra versão; processe a gravação novamente desde o início.',
    'Frames must be filtered in order, each once.':
        'As imagens têm de ser filtradas por ordem, cada uma uma só vez.',
    # --- pose/models.py --------------------------------------------------------------------------
    'The package {wheel_package}=={wheel_version}, which holds the pose model files, could not be downloaded; connect to the internet once, or download that wheel elsewhere and run `{install_command} --wheel PATH`.':
        'Não foi possível transferir o pacote {wheel_package}=={wheel_version}, que contém os ficheiros do modelo de pose; ligue-se uma vez à Internet, ou transfira esse wheel noutro computador e execute `{install_command} --wheel CAMINHO`.',
    'The pose model file {name} is missing from {folder}; run `{install_command}` to set it up.':
        'Falta o ficheiro do modelo de pose {name} em {folder}; execute `{install_command}` para o instalar.',
    'The pose model file {name} in {folder} is damaged or not the expected version; run `{install_command}` to replace it.':
        'O ficheiro do modelo de pose {name} em {folder} está danificado ou não é a versão esperada; execute `{install_command}` para o substituir.',
    '{wheel} is not a readable wheel (zip) file.':
        '{wheel} não é um ficheiro wheel (zip) legível.',
    'The model folder {target} cannot be created: {strerror}.':
        'Não é possível criar a pasta dos modelos {target}: {strerror}.',
    'The wheel {wheel} does not exist; check the path.':
        'O wheel {wheel} não existe; verifique o caminho.',
    '{wheel_name} does not contain {wheel_path}; use the wheel {wheel_package}=={wheel_version}.':
        '{wheel_name} não contém {wheel_path}; use o wheel {wheel_package}=={wheel_version}.',
    '{wheel_path} in {wheel_name} is not the expected file (sha256 differs); use the wheel {wheel_package}=={wheel_version}.':
        '{wheel_path} em {wheel_name} não é o ficheiro esperado (o sha256 é diferente); use o wheel {wheel_package}=={wheel_version}.',
    # --- pose/roles.py ---------------------------------------------------------------------------
    'Each lower suit colour bound must be at most the upper one.':
        'Cada limite inferior da cor do fato tem de ser, no máximo, igual ao superior.',
    'The suit fractions must be between 0 and 1.':
        'As frações do fato têm de estar entre 0 e 1.',
    'The saved role evidence is from another version; process the recording again from the start.':
        'Os indícios de papéis guardados são de outra versão; processe a gravação novamente desde o início.',
    'The suit colour {name} bound must be three numbers H (0-180), S (0-255), V (0-255).':
        'O limite {name} da cor do fato tem de ser três números: H (0-180), S (0-255), V (0-255).',
    # --- pose/skeleton_fit.py --------------------------------------------------------------------
    'A recorded height of {height_m:.2f} m cannot be fitted; enter it in metres.':
        'Não é possível ajustar uma altura registada de {height_m:.2f} m; introduza-a em metros.',
    'The skeleton cannot be fitted: no frame has a usable 2D joint.':
        'Não é possível ajustar o esqueleto: nenhuma imagem tem uma articulação 2D utilizável.',
    'The skeleton cannot be fitted without a first placement of each frame.':
        'Não é possível ajustar o esqueleto sem uma primeira colocação de cada imagem.',
    'Fitted placement does not know the {convention} skeleton yet; use metric-height.':
        'A colocação ajustada ainda não conhece o esqueleto {convention}; use metric-height.',
    # --- pose/swaps.py ---------------------------------------------------------------------------
    'The convention {convention} names no shoulders and hips.':
        'A convenção {convention} não indica ombros nem ancas.',
    'The saved swap-repair state is from another version; process the recording again from the start.':
        'O estado de correção de trocas guardado é de outra versão; processe a gravação novamente desde o início.',
    # --- pose/tracking.py ------------------------------------------------------------------------
    'A {convention} skeleton has {num_joints} joints, not {n_joints}.':
        'Um esqueleto {convention} tem {num_joints} articulações, não {n_joints}.',
    "The video's frame rate must be above 0 to track people.":
        'A frequência de imagem do vídeo tem de ser superior a 0 para seguir pessoas.',
    'The saved tracking state is from another version; process the recording again from the start.':
        'O estado de seguimento guardado é de outra versão; processe a gravação novamente desde o início.',
    # --- pose/video.py ---------------------------------------------------------------------------
    'The analysis rate must be more than 0 frames per second, not {analysis_fps:g}.':
        'A frequência de análise tem de ser superior a 0 imagens por segundo, não {analysis_fps:g}.',
    'The start frame must be 0 or more, not {start_frame}.':
        'A imagem inicial tem de ser 0 ou mais, não {start_frame}.',
    'The long side limit must be at least 16 px, not {max_long_side}.':
        'O limite do lado maior tem de ser de pelo menos 16 px, não {max_long_side}.',
    'The analysis step must be 1 frame or more, not {step}.':
        'O passo de análise tem de ser de 1 imagem ou mais, não {step}.',
    '{path_name} is truncated or damaged: only {index} of its {frame_count} frames could be read.':
        '{path_name} está truncado ou danificado: só foi possível ler {index} das suas {frame_count} imagens.',
    # --- reports/i18n.py -------------------------------------------------------------------------
    'The report language must be one of {languages}, not {lang!r}.':
        'A língua do relatório tem de ser uma de {languages}, não {lang!r}.',
    # --- reports/layout.py -----------------------------------------------------------------------
    'The report fonts (DejaVu Sans, shipped with matplotlib) cannot be read; reinstall the application.':
        'Não é possível ler os tipos de letra do relatório (DejaVu Sans, incluídos no matplotlib); reinstale a aplicação.',
    # --- reports/mesh_views.py -------------------------------------------------------------------
    'There is no body to show in that frame.':
        'Não há nenhum corpo para mostrar nessa imagem.',
    'open3d cannot {what} on this computer (exit {returncode}); the skeleton views still show the run.':
        'O open3d não consegue {what} neste computador (saída {returncode}); as vistas do esqueleto continuam a mostrar o processamento.',
    'open3d rendered no picture.':
        'O open3d não desenhou nenhuma imagem.',
    'open3d gave no {mode} within {timeout_s:g} s.':
        'O open3d não deu nenhuma {mode} em {timeout_s:g} s.',
    # --- reports/pdf.py --------------------------------------------------------------------------
    'There is nothing to report for {child_code}: no processed session in the chosen period.':
        'Não há nada a relatar para {child_code}: nenhuma sessão processada no período escolhido.',
    'The paper size must be a4 or letter, not {paper!r}.':
        'O tamanho do papel tem de ser a4 ou letter, não {paper!r}.',
    'The folder {parent} does not exist; choose where to save the report.':
        'A pasta {parent} não existe; escolha onde guardar o relatório.',
    # --- reports/validation_pdf.py ---------------------------------------------------------------
    'The folder {parent} does not exist; choose where to save the validation report.':
        'A pasta {parent} não existe; escolha onde guardar o relatório de validação.',
    # --- services/_validate.py -------------------------------------------------------------------
    "The patient code {text!r} is not valid: use 1 to 32 letters, digits, '-', '_' or '.', starting with a letter or digit (a pseudonym such as C017, never a name).":
        'O código de paciente {text!r} não é válido: use de 1 a 32 letras, algarismos, «-», «_» ou «.», a começar por uma letra ou um algarismo (um pseudónimo como C017, nunca um nome).',
    'The patient code {text!r} is not a pseudonym this clinic accepts: use 1 to 16 capital letters and digits, in groups joined by dashes (for example C017 or T-PJ): a pseudonym, never a name.':
        'O código de paciente {text!r} não é um pseudónimo que esta clínica aceite: use de 1 a 16 letras maiúsculas e algarismos, em grupos unidos por hífenes (por exemplo, C017 ou T-PJ): um pseudónimo, nunca um nome.',
    'The {what} must be a date (YYYY-MM-DD).':
        'Campo «{what}»: tem de ser uma data (AAAA-MM-DD).',
    'The {what} {value} is in the future; check the date.':
        'Campo «{what}»: {value} está no futuro; verifique a data.',
    'The birth month {text!r} is not valid; write year and month as YYYY-MM, e.g. 2019-04.':
        'O mês de nascimento {text!r} não é válido; escreva o ano e o mês como AAAA-MM, por exemplo, 2019-04.',
    'The birth month {text} is in the future; check the date.':
        'O mês de nascimento {text} está no futuro; verifique a data.',
    'The {what} is too long ({result} characters; at most {max_len}).':
        'Campo «{what}»: é demasiado longo ({result} caracteres; no máximo {max_len}).',
    'The {what} holds a NUL character (from pasted binary data); type or paste it again as plain text.':
        'Campo «{what}»: contém um carácter NUL (de dados binários colados); escreva-o ou cole-o novamente como texto simples.',
    'The role {value!r} is not known: use {role}.':
        'O papel {value!r} não é conhecido: use {role}.',
    'The sex {value!r} is not known: use {sex} or leave it out.':
        'O sexo {value!r} não é conhecido: use {sex} ou deixe em branco.',
    'The height source {value!r} is not known: use {heightsource}.':
        'A origem da altura {value!r} não é conhecida: use {heightsource}.',
    'The {what} {value!r} is not a date; write it as YYYY-MM-DD, e.g. 2026-03-14.':
        'Campo «{what}»: {value!r} não é uma data; escreva-a como AAAA-MM-DD, por exemplo, 2026-03-14.',
    # --- services/archived.py --------------------------------------------------------------------
    '{patient_code} is archived and left out of {what}: add --include-archived to include them, or restore the record first (clinic-app patients archive {patient_code} --restore).':
        '{patient_code} está arquivado e fica fora de {what}: acrescente --include-archived para o incluir, ou restaure primeiro o registo (clinic-app patients archive {patient_code} --restore).',
    # --- services/calibration.py -----------------------------------------------------------------
    'A depth of {z:g} m is outside {min_depth_m:g}-{max_depth_m:g} m; enter the distance from the camera to the person in metres.':
        'Uma profundidade de {z:g} m está fora do intervalo de {min_depth_m:g} a {max_depth_m:g} m; introduza a distância da câmara à pessoa em metros.',
    "This person's detection has no usable scale; choose another frame.":
        'A deteção desta pessoa não tem uma escala utilizável; escolha outra imagem.',
    'Frame {frame_index} of {video_path_name} cannot be read.':
        'Não é possível ler a imagem {frame_index} de {video_path_name}.',
    'The focal model needs samples of at least two people of different heights (e.g. a child and a therapist).':
        'O modelo focal precisa de amostras de pelo menos duas pessoas de alturas diferentes (por exemplo, uma criança e um terapeuta).',
    'Give the focal model a name, e.g. the camera and the date.':
        'Dê um nome ao modelo focal, por exemplo, a câmara e a data.',
    'Enter the image width and height in pixels.':
        'Introduza a largura e a altura da imagem em píxeis.',
    'The focal lengths fx and fy must be positive numbers of pixels.':
        'As distâncias focais fx e fy têm de ser números positivos de píxeis.',
    'The principal point (cx, cy) must lie inside the image.':
        'O ponto principal (cx, cy) tem de estar dentro da imagem.',
    "Enter the checkerboard's inner corners (at least 2 x 2) and square size.":
        'Introduza os cantos interiores do tabuleiro de xadrez (pelo menos 2 x 2) e o tamanho das casas.',
    'The checkerboard was found in {obj_pts} of {images} photos; at least 3 are needed. Check the inner corner count ({cols} x {rows}) and that the whole board is in view.':
        'O tabuleiro de xadrez foi encontrado em {obj_pts} de {images} fotografias; são precisas pelo menos 3. Verifique o número de cantos interiores ({cols} x {rows}) e se o tabuleiro inteiro está visível.',
    '{video_path_name} cannot be opened as a video.':
        'Não é possível abrir {video_path_name} como vídeo.',
    'The image {item} cannot be read.':
        'Não é possível ler a imagem {item}.',
    'All checkerboard photos must have the same size (same camera, same setting).':
        'Todas as fotografias do tabuleiro de xadrez têm de ter o mesmo tamanho (mesma câmara, mesma definição).',
    # --- services/camera_calibration.py ----------------------------------------------------------
    'No recording is filmed by camera {camera_name!r}; attach it to recordings with `clinic-app recordings set-camera` first.':
        'Nenhuma gravação foi filmada pela câmara {camera_name!r}; associe-a primeiro às gravações com `clinic-app recordings set-camera`.',
    'No recording of camera {camera_name!r} has been processed yet; process one (`clinic-app process`) and calibrate again.':
        'Ainda não foi processada nenhuma gravação da câmara {camera_name!r}; processe uma (`clinic-app process`) e calibre novamente.',
    'Camera {camera_name!r} is calibrated ({value}); that calibration is better than an estimate from the people and is kept.':
        'A câmara {camera_name!r} está calibrada ({value}); essa calibração é melhor do que uma estimativa a partir das pessoas e é mantida.',
    'There is no camera {name!r}. Known cameras: {listed}.':
        'Não existe a câmara {name!r}. Câmaras conhecidas: {listed}.',
    "Recording {recording_id} is {width}x{height} px, another shape than camera {camera_name!r}'s {size}x{size2}: one camera records one frame shape.":
        'A gravação {recording_id} tem {width}x{height} px, uma forma diferente da da câmara {camera_name!r} ({size}x{size2}): uma câmara grava uma só forma de imagem.',
    # --- services/camera_model.py ----------------------------------------------------------------
    '{size}, another shape; calibrate the camera at this frame size or attach another camera.':
        '{size}, outra forma; calibre a câmara neste tamanho de imagem ou associe outra câmara.',
    "Unknown focal model {focal_model!r}; choose auto (the best the clinic has) or paper (the paper's Kinect set-up).":
        'Modelo focal desconhecido {focal_model!r}; escolha auto (o melhor que a clínica tem) ou paper (a montagem Kinect do artigo).',
    # --- services/cluster.py ---------------------------------------------------------------------
    "A claim's lease must be longer than 0 seconds, not {lease_s:g}.":
        'A concessão de uma reserva tem de durar mais de 0 segundos, não {lease_s:g}.',
    "A cluster's workers share one database, and a SQLite file is on this machine only: name a PostgreSQL database (--db postgresql+psycopg://user@host/clinic), or process on this machine with --workers N.":
        'Os trabalhadores de um cluster partilham uma base de dados, e um ficheiro SQLite só existe neste computador: indique uma base de dados PostgreSQL (--db postgresql+psycopg://utilizador@servidor/clinic) ou processe neste computador com --workers N.',
    'A worker processes 1 to 64 recordings at once, not {slots}.':
        'Um trabalhador processa de 1 a 64 gravações de cada vez, não {slots}.',
    "Processing on a cluster needs Dask distributed, which is not installed here: install it with `pip install 'clinic_app[cluster]'` on this machine and on every worker machine.":
        "O processamento num cluster precisa do Dask distributed, que não está instalado aqui: instale-o com `pip install 'clinic_app[cluster]'` neste computador e em cada computador trabalhador.",
    'No Dask scheduler answered at {address}: start one with `clinic-app cluster scheduler` (and workers with `clinic-app cluster worker ADDRESS`) and check the address.':
        'Nenhum escalonador Dask respondeu em {address}: inicie um com `clinic-app cluster scheduler` (e trabalhadores com `clinic-app cluster worker ENDEREÇO`) e verifique o endereço.',
    'The Dask scheduler at {address} could not be reached; start it with `clinic-app cluster scheduler` and check the address.':
        'Não foi possível contactar o escalonador Dask em {address}; inicie-o com `clinic-app cluster scheduler` e verifique o endereço.',
    # --- services/desktop_entry.py ---------------------------------------------------------------
    'The application icon {path} is missing from this installation; reinstall clinic_app.':
        'Falta o ícone da aplicação {path} nesta instalação; reinstale o clinic_app.',
    'No `clinic-app` command was found to start from the menu; install clinic_app (bash installer/setup.sh) first.':
        'Não foi encontrado nenhum comando `clinic-app` para arrancar a partir do menu; instale primeiro o clinic_app (bash installer/setup.sh).',
    # --- services/equipment.py -------------------------------------------------------------------
    'A camera name must be 1 to {camera_name_max} characters.':
        'O nome de uma câmara tem de ter de 1 a {camera_name_max} caracteres.',
    'A camera name may not hold control characters (tabs, line breaks, NUL); type it again.':
        'O nome de uma câmara não pode conter caracteres de controlo (tabulações, quebras de linha, NUL); escreva-o novamente.',
    "The camera's {what} must be a positive number, not {value}.":
        'Campo «{what}» da câmara: tem de ser um número positivo, não {value}.',
    "The camera's {what} of {value} px is beyond any camera (at most {max_image_side_px:,} px); check the number.":
        'Campo «{what}» da câmara: {value} px está além de qualquer câmara (no máximo {max_image_side_px:,} px); verifique o número.',
    'No focal model is active; fit one with `clinic-app focal fit` or activate one.':
        'Não há nenhum modelo focal ativo; ajuste um com `clinic-app focal fit` ou ative um.',
    "A focal model's slope and intercept must be finite numbers.":
        'O declive e a ordenada na origem de um modelo focal têm de ser números finitos.',
    'A focal model must grow with height (slope {slope:g} px/m is not positive).':
        'Um modelo focal tem de crescer com a altura (o declive de {slope:g} px/m não é positivo).',
    'A focal model needs a name.':
        'Um modelo focal precisa de um nome.',
    "A focal model's name must be 1 to {focal_name_max} characters of text ({model_name} given).":
        'O nome de um modelo focal tem de ter de 1 a {focal_name_max} caracteres de texto (foi indicado {model_name}).',
    '{file_name} was already imported {where}; the same file is not imported twice.':
        '{file_name} já foi importado {where}; o mesmo ficheiro não é importado duas vezes.',
    'Distortion must be 4, 5, 8, 12 or 14 finite OpenCV coefficients (k1 k2 p1 p2 k3...).':
        'A distorção tem de ser 4, 5, 8, 12 ou 14 coeficientes finitos do OpenCV (k1 k2 p1 p2 k3...).',
    'A camera named {name!r} already exists.':
        'Já existe uma câmara chamada {name!r}.',
    'There is no camera {name_or_id!r}.':
        'Não existe a câmara {name_or_id!r}.',
    # --- services/export.py ----------------------------------------------------------------------
    'Run {run_id} has no {what} stored yet; process the recording first.':
        'O processamento {run_id} ainda não tem {what} guardados; processe primeiro a gravação.',
    'A person is exported as {person_formats}; {path_name} is none of these.':
        'Uma pessoa é exportada como {person_formats}; {path_name} não é nenhum destes.',
    'Run {run_id} has no person (track) {track_id}.':
        'O processamento {run_id} não tem a pessoa {track_id}.',
    'Person {track_id} of run {run_id} was never reconstructed.':
        'A pessoa {track_id} do processamento {run_id} nunca foi reconstruída.',
    # --- services/fitting.py ---------------------------------------------------------------------
    "Person {track_id} cannot be fitted: no height on record and no frame shows legs, hips, shoulders and head; enter the person's height.":
        'Não é possível ajustar a pessoa {track_id}: não tem altura registada e nenhuma imagem mostra pernas, ancas, ombros e cabeça; introduza a altura da pessoa.',
    "Fitted placement needs the camera's intrinsics; calibrate the recording's camera (checkerboard) or enter its factory values, then fit again.":
        'A colocação ajustada precisa dos parâmetros intrínsecos da câmara; calibre a câmara da gravação (tabuleiro de xadrez) ou introduza os valores de fábrica e ajuste novamente.',
    'Run {run_id} holds no person to fit.':
        'O processamento {run_id} não contém nenhuma pessoa a ajustar.',
    'Run {run} holds the fitted skeletons':
        'O processamento {run} contém os esqueletos ajustados',
    "Fitting person {track}'s skeleton":
        'A ajustar o esqueleto da pessoa {track}',
    # --- services/focal.py -----------------------------------------------------------------------
    'The body size of the pose backend {descriptor_name!r} is not known, so no focal model can be derived for it; fit one from calibration samples with `clinic-app focal fit`.':
        'O tamanho do corpo do modelo de pose {descriptor_name!r} não é conhecido, pelo que não é possível derivar um modelo focal para ele; ajuste um a partir de amostras de calibração com `clinic-app focal fit`.',
    'The camera {camera_name!r} has no intrinsics; add them with `clinic-app cameras add` (--fx --fy --cx --cy, --from-pose2sim or --checkerboard), or fit a focal model from samples with `clinic-app focal fit`.':
        'A câmara {camera_name!r} não tem parâmetros intrínsecos; acrescente-os com `clinic-app cameras add` (--fx --fy --cx --cy, --from-pose2sim ou --checkerboard), ou ajuste um modelo focal a partir de amostras com `clinic-app focal fit`.',
    '{where}: the {what} must be a finite number, not {value!r}.':
        '{where}: o campo «{what}» tem de ser um número finito, não {value!r}.',
    '{where}: the focal length must be a positive number of pixels, not {f:g}.':
        '{where}: a distância focal tem de ser um número positivo de píxeis, não {f:g}.',
    '{p_name} needs a header row with the columns {csv_focal_columns} (or {csv_scale_columns}); it has {value}.':
        '{p_name} precisa de uma linha de cabeçalho com as colunas {csv_focal_columns} (ou {csv_scale_columns}); tem {value}.',
    '{p_name} holds no samples below its header.':
        '{p_name} não contém amostras abaixo do cabeçalho.',
    "Unknown loss {loss!r}; use 'weighted' (the paper's) or 'plain'.":
        'Perda desconhecida {loss!r}; use «weighted» (a do artigo) ou «plain».',
    'There is no focal model {value}; see `clinic-app focal list`.':
        'Não existe o modelo focal {value}; consulte `clinic-app focal list`.',
    'There is no focal model {mid}; see `clinic-app focal list`.':
        'Não existe o modelo focal {mid}; consulte `clinic-app focal list`.',
    '{where}: the {what} {value!r} is not a number.':
        '{where}: o campo «{what}» {value!r} não é um número.',
    '{where} has no {col}.':
        '{where} não tem {col}.',
    '{where} needs a focal_px, or both s and box_size_px, besides height_m and depth_m.':
        '{where} precisa de um focal_px, ou de s e box_size_px, além de height_m e depth_m.',
    'The sample file {p} does not exist.':
        'O ficheiro de amostras {p} não existe.',
    'The sample file {p} cannot be read as text: {exc}.':
        'Não é possível ler o ficheiro de amostras {p} como texto: {exc}.',
    'A focal model id is a number (see `clinic-app focal list`), not {model_id!r}.':
        'O identificador de um modelo focal é um número (consulte `clinic-app focal list`), não {model_id!r}.',
    '{where}: the scale s and the box size must be positive.':
        '{where}: a escala s e o tamanho da caixa têm de ser positivos.',
    # --- services/measures.py --------------------------------------------------------------------
    'Measures need a saved processing run.':
        'As medidas precisam de um processamento guardado.',
    'The start date {date_from} is after the end date {date_to}; swap them.':
        'A data de início {date_from} é posterior à data de fim {date_to}; troque-as.',
    '{child_code} is a {role_value}: measures and reports follow a child; give the code of a child of the sessions.':
        '{child_code} é {role_value}: as medidas e os relatórios dizem respeito a uma criança; indique o código de uma criança das sessões.',
    'Measures of the session of {date}':
        'Medidas da sessão de {date}',
    # --- services/meshes.py ----------------------------------------------------------------------
    'Frame {frame_index} of {video} cannot be read; choose a frame the recording has.':
        'Não é possível ler a imagem {frame_index} de {video}; escolha uma imagem que a gravação tenha.',
    '{target} is a file; the meshes of a run go into a folder.':
        '{target} é um ficheiro; as malhas de um processamento vão para uma pasta.',
    'Frame {frame} of run {run_id} has no body; frames {frames} to {frames2} have ({frames3} of them).':
        'A imagem {frame} do processamento {run_id} não tem corpo; as imagens {frames} a {frames2} têm ({frames3} delas).',
    'Run {run_id} ({backend}) holds no body meshes: only runs of the crmh backend processed by this version store them; process the recording with --backend crmh.':
        'O processamento {run_id} ({backend}) não contém malhas do corpo: só os processamentos do modelo crmh feitos por esta versão as guardam; processe a gravação com --backend crmh.',
    'The meshes need the SMPL model: {crmh_files}.':
        'As malhas precisam do modelo SMPL: {crmh_files}.',
    '{target} already holds {taken} mesh files of these frames (first: {taken2}); add --overwrite or choose another folder.':
        '{target} já contém {taken} ficheiros de malhas destas imagens (o primeiro: {taken2}); acrescente --overwrite ou escolha outra pasta.',
    '{count} meshes written':
        '{count} malhas gravadas',
    # --- services/model_files.py -----------------------------------------------------------------
    'The {backend_name} backend takes no model files chosen one by one.':
        'O modelo {backend_name} não aceita ficheiros de modelo escolhidos um a um.',
    'The {backend_name} backend has no model file {name!r}.':
        'O modelo {backend_name} não tem o ficheiro de modelo {name!r}.',
    'The {backend_name} backend has no model file {name!r}; the files it can be given are: {known}.':
        'O modelo {backend_name} não tem o ficheiro de modelo {name!r}; os ficheiros que lhe podem ser indicados são: {known}.',
    '{location} cannot be used as {name}: {module}.':
        'Não é possível usar {location} como {name}: {module}.',
    # --- services/pipeline.py --------------------------------------------------------------------
    "Run {run_id}'s saved state does not match its stored frames; start a new run of this recording.":
        'O estado guardado do processamento {run_id} não corresponde às imagens guardadas; inicie um novo processamento desta gravação.',
    'Saved frames up to {stop}':
        'Imagens guardadas até à {stop}',
    'Frame {frame} of {total}':
        'Imagem {frame} de {total}',
    # --- services/process_runner.py --------------------------------------------------------------
    'Processing stopped unexpectedly (the model process ended with exit code {code}). What was saved is kept; use Resume interrupted to continue.':
        'O processamento parou inesperadamente (o processo do modelo terminou com o código de saída {code}). O que foi guardado mantém-se; use «Retomar interrompidos» para continuar.',
    # --- services/processing.py ------------------------------------------------------------------
    'A chunk must hold at least one frame.':
        'Um bloco tem de conter pelo menos uma imagem.',
    'The left/right swap window must be longer than 0 seconds.':
        'A janela de trocas esquerda/direita tem de durar mais de 0 segundos.',
    'The number of frames to process must be at least 1.':
        'O número de imagens a processar tem de ser pelo menos 1.',
    'The analysis rate must be more than 0 and at most 1000 frames per second, not {analysis_fps:g}.':
        'A frequência de análise tem de ser superior a 0 e no máximo 1000 imagens por segundo, não {analysis_fps:g}.',
    'The processing size (long side) must be 160 to 16384 pixels, or 0 for full resolution.':
        'O tamanho de processamento (lado maior) tem de ser de 160 a 16384 píxeis, ou 0 para a resolução completa.',
    '{path_name} has changed since it was imported; import the file again as a new recording.':
        '{path_name} foi alterado desde que foi importado; importe o ficheiro novamente como uma nova gravação.',
    'Session {session_id} has no recordings; import one first.':
        'A sessão {session_id} não tem gravações; importe primeiro uma.',
    'Processing has no option {unknown!r}; known: {known}.':
        'O processamento não tem a opção {unknown!r}; conhecidas: {known}.',
    'Done: {frames} frames':
        'Concluído: {frames} imagens',
    'Recording {number} of {count}: {message}':
        'Gravação {number} de {count}: {message}',
    'Run {run_id} has frames but no saved state; start a new run of this recording.':
        'O processamento {run_id} tem imagens, mas nenhum estado guardado; inicie um novo processamento desta gravação.',
    # --- services/queue.py -----------------------------------------------------------------------
    'The number of workers must be 1 to {max_workers}, not {workers}.':
        'O número de trabalhadores tem de ser de 1 a {max_workers}, não {workers}.',
    # --- services/records.py ---------------------------------------------------------------------
    'Cannot change {unknown} of a patient; changeable: {editable}.':
        'Não é possível alterar {unknown} de um paciente; alteráveis: {editable}.',
    'Nothing to correct: give a new height, a new date, or both.':
        'Nada a corrigir: indique uma nova altura, uma nova data, ou ambas.',
    'The {what} {day} is before {patient_code} was born ({birth_year_month}); check the date.':
        'Campo «{what}»: {day} é anterior ao nascimento de {patient_code} ({birth_year_month}); verifique a data.',
    'A patient with code {twin!r} already exists; choose another code or use the existing record.':
        'Já existe um paciente com o código {twin!r}; escolha outro código ou use o registo existente.',
    '{patient_code} is archived; restore them first (clinic-app patients archive {patient_code} --restore) to add a height.':
        '{patient_code} está arquivado; restaure-o primeiro (clinic-app patients archive {patient_code} --restore) para acrescentar uma altura.',
    'There is no patient {patient_id}.':
        'Não existe o paciente {patient_id}.',
    '{child_code} is registered as a {role_value}, not a child.':
        '{child_code} está registado como {role_value}, não como criança.',
    '{child_code} is archived; restore the record before adding sessions.':
        '{child_code} está arquivado; restaure o registo antes de acrescentar sessões.',
    '{therapist_code} is registered as a {role_value}, not a therapist.':
        '{therapist_code} está registado como {role_value}, não como terapeuta.',
    # --- services/references.py ------------------------------------------------------------------
    "{name}'s markers are not a joint set this application knows (such as OpenPose BODY_25B as Pose2Sim writes it); its first markers are: {markers}.":
        'Os marcadores de {name} não são um conjunto de articulações que esta aplicação conheça (como o OpenPose BODY_25B escrito pelo Pose2Sim); os primeiros marcadores são: {markers}.',
    "{path_name}'s skeleton is neither the CMU one (31 joints, Hips, LeftUpLeg...) nor this application's BVH export ({common_joints}...): its joints are {joint_names}...":
        'O esqueleto de {path_name} não é o da CMU (31 articulações, Hips, LeftUpLeg...) nem o da exportação BVH desta aplicação ({common_joints}...): as suas articulações são {joint_names}...',
    "{path_name} holds no Motive skeleton (no bone {missing!r}; it has {tracks} rigid bodies or markers): export the take with its skeleton's bones to use it as a reference.":
        '{path_name} não contém nenhum esqueleto do Motive (não tem o osso {missing!r}; tem {tracks} corpos rígidos ou marcadores): exporte a captura com os ossos do esqueleto para a usar como referência.',
    'The reference file {path} does not exist (or is a folder).':
        'O ficheiro de referência {path} não existe (ou é uma pasta).',
    '{path_name} holds no usable frames (fewer than two, or no joint ever seen).':
        '{path_name} não contém imagens utilizáveis (menos de duas, ou nenhuma articulação alguma vez vista).',
    "{path_name} is longer than a reference this application keeps ({shape} frames); cut it to the recording's length.":
        '{path_name} é mais longo do que uma referência que esta aplicação guarda ({shape} imagens); corte-o ao comprimento da gravação.',
    '{calibration_name} has no camera {camera!r}; it has {cams}.':
        '{calibration_name} não tem a câmara {camera!r}; tem {cams}.',
    "With --calibration, name the recording's camera (--camera cam_01).":
        'Com --calibration, indique a câmara da gravação (--camera cam_01).',
    'Reference {info_id} belongs to recording {recording_id}, not to recording {recording_id2}.':
        'A referência {info_id} pertence à gravação {recording_id}, não à gravação {recording_id2}.',
    '{source} is already stored for recording {recording_id} as reference {other_id}.':
        '{source} já está guardado para a gravação {recording_id} como referência {other_id}.',
    'Recording {recording_id} has no stored reference: give one with --reference FILE, or store one with `clinic-app references import`.':
        'A gravação {recording_id} não tem nenhuma referência guardada: indique uma com --reference FICHEIRO, ou guarde uma com `clinic-app references import`.',
    'Recording {recording_id} has {stored} stored references ({stored2}); choose one with --reference-id.':
        'A gravação {recording_id} tem {stored} referências guardadas ({stored2}); escolha uma com --reference-id.',
    '{path_name}: a reference must be a TRC file (.trc), C3D (.c3d), Kinect v2 or OptiTrack Motive CSV (.csv), Azure Kinect Body Tracking JSON (.json) or BVH (.bvh).':
        '{path_name}: uma referência tem de ser um ficheiro TRC (.trc), C3D (.c3d), CSV do Kinect v2 ou do OptiTrack Motive (.csv), JSON do Azure Kinect Body Tracking (.json) ou BVH (.bvh).',
    # --- services/replacement.py -----------------------------------------------------------------
    'Run {run_id} is {status_value}; finish it (process the recording again to resume) before correcting its roles.':
        'O processamento {run_id} está no estado «{status_value}»; termine-o (processe a gravação novamente para o retomar) antes de corrigir os papéis.',
    'Run {run_id} holds no person to place again.':
        'O processamento {run_id} não contém nenhuma pessoa a colocar novamente.',
    'Run {run} holds the corrected placement':
        'O processamento {run} contém a colocação corrigida',
    'Run {run_id} has no person (track) {missing}.':
        'O processamento {run_id} não tem a pessoa {missing}.',
    'Placing person {track} again':
        'A colocar novamente a pessoa {track}',
    # --- services/reports.py ---------------------------------------------------------------------
    "The snapshots' frames have no body meshes of the child or the therapist.":
        'As imagens dos instantâneos não têm malhas do corpo da criança nem do terapeuta.',
    'The mesh pictures could not be put together.':
        'Não foi possível juntar as imagens das malhas.',
    'The paper size must be one of {paper_sizes}, not {paper!r}.':
        'O tamanho do papel tem de ser um de {paper_sizes}, não {paper!r}.',
    'There is nothing to report for {child_code} yet: no session{period} has a processed recording. Import a recording and process it first (clinic-app recordings import, then clinic-app process).':
        'Ainda não há nada a relatar para {child_code}: nenhuma sessão{period} tem uma gravação processada. Importe uma gravação e processe-a primeiro (clinic-app recordings import e depois clinic-app process).',
    'The notes are longer than 10,000 characters; shorten them.':
        'As notas têm mais de 10 000 caracteres; encurte-as.',
    'Drawing the PDF':
        'A desenhar o PDF',
    # --- services/run_failure.py -----------------------------------------------------------------
    'The disk holding the clinic database is full: processing stopped and the {frames} frames before it are saved. Free some space and run the same command again to resume.':
        'O disco da base de dados clínica está cheio: o processamento parou e as {frames} imagens anteriores estão guardadas. Liberte algum espaço e execute novamente o mesmo comando para retomar.',
    'The disk holding the clinic database is full: processing stopped and the frames before it are saved. Free some space and run the same command again to resume.':
        'O disco da base de dados clínica está cheio: o processamento parou e as imagens anteriores estão guardadas. Liberte algum espaço e execute novamente o mesmo comando para retomar.',
    'The disk holding the clinic database is full: processing stopped and no frame had been saved yet. Free some space and run the same command again to resume.':
        'O disco da base de dados clínica está cheio: o processamento parou e ainda não tinha sido guardada nenhuma imagem. Liberte algum espaço e execute novamente o mesmo comando para retomar.',
    'Processing stopped on an unexpected error; what was saved is kept. Run again with --verbose for details.':
        'O processamento parou devido a um erro inesperado; o que foi guardado mantém-se. Execute novamente com --verbose para ver os detalhes.',
    'Processing stopped on an unexpected error; see the log.':
        'O processamento parou devido a um erro inesperado; veja o registo.',
    # --- services/run_lock.py --------------------------------------------------------------------
    'The disk holding the clinic database is full (less than {reserve_bytes} KiB free), so processing would stop at once; nothing was started. Free some space and run the same command again.':
        'O disco da base de dados clínica está cheio (menos de {reserve_bytes} KiB livres), pelo que o processamento pararia de imediato; nada foi iniciado. Liberte algum espaço e execute novamente o mesmo comando.',
    'Recording {recording_id} is already being processed ({holder}); wait for it to finish or stop it, then run again (it resumes where it stopped).':
        'A gravação {recording_id} já está a ser processada ({holder}); espere que termine ou pare-a e depois execute novamente (retoma onde parou).',
    # --- services/settings.py --------------------------------------------------------------------
    'The settings file was written by a newer clinic_app (schema {version}); update the application or delete the settings file to start afresh.':
        'O ficheiro de definições foi escrito por um clinic_app mais recente (esquema {version}); atualize a aplicação ou apague o ficheiro de definições para recomeçar.',
    'The model files in the settings file are not a list of paths; choose them again in Settings (or delete model_files from {settings_path}).':
        'Os ficheiros de modelo no ficheiro de definições não são uma lista de caminhos; escolha-os novamente nas Definições (ou apague model_files de {settings_path}).',
    'The suit colour in the settings file is not a pair of HSV bounds; pick the suit colour again in Settings.':
        'A cor do fato no ficheiro de definições não é um par de limites HSV; escolha novamente a cor do fato nas Definições.',
    "The settings file's schema_version {json} is not a whole number; delete the file to start from the defaults.":
        'O schema_version {json} do ficheiro de definições não é um número inteiro; apague o ficheiro para começar com os valores predefinidos.',
    'Click on the suit itself to sample its colour.':
        'Clique no próprio fato para recolher a sua cor.',
    "The suit colour's lower bound must not exceed its upper bound.":
        'O limite inferior da cor do fato não pode exceder o limite superior.',
    "The settings name no pose backend; choose one in Settings (the bundled one is 'blazepose').":
        'As definições não indicam nenhum modelo de pose; escolha um nas Definições (o incluído é «blazepose»).',
    "Processing runs in a 'process' or a 'thread'; the settings file says {processing_runner!r}.":
        'O processamento corre num «process» ou num «thread»; o ficheiro de definições diz {processing_runner!r}.',
    "The window's language must be one of {gui_languages}; the settings file says {language!r}.":
        'A língua da janela tem de ser uma de {gui_languages}; o ficheiro de definições diz {language!r}.',
    'The people limit must be 1 to {max_people_limit}, not {max_people}.':
        'O limite de pessoas tem de ser de 1 a {max_people_limit}, não {max_people}.',
    'The processing size must be 0 (full resolution) or at least 160 pixels.':
        'O tamanho de processamento tem de ser 0 (resolução completa) ou pelo menos 160 píxeis.',
    'The suit colour in the settings file is not three numbers; pick the suit colour again in Settings.':
        'A cor do fato no ficheiro de definições não é três números; escolha novamente a cor do fato nas Definições.',
    'The settings file says {key} is {json}, which is not {words}; correct it in Settings (or in {settings_path}), or delete the file to start from the defaults.':
        'O ficheiro de definições diz que {key} é {json}, o que não é {words}; corrija-o nas Definições (ou em {settings_path}), ou apague o ficheiro para começar com os valores predefinidos.',
    "The suit colour's {name} bound {triple} is outside hue 0-180, saturation 0-255, value 0-255.":
        'O limite {name} da cor do fato, {triple}, está fora de matiz 0-180, saturação 0-255, valor 0-255.',
    # --- services/validation.py ------------------------------------------------------------------
    'The reference and the recording share too few joints to align.':
        'A referência e a gravação partilham demasiado poucas articulações para serem alinhadas.',
    'Recording {recording_id} has no finished run to validate; process it first.':
        'A gravação {recording_id} não tem nenhum processamento concluído a validar; processe-a primeiro.',
    'No person of the recording overlaps the reference in time; give the time offset (--offset) or check that they show the same take.':
        'Nenhuma pessoa da gravação coincide no tempo com a referência; indique o desfasamento (--offset) ou verifique se mostram a mesma captura.',
    # --- services/video_export.py ----------------------------------------------------------------
    "This installation's PyAV has no H.264 encoder (libx264); reinstall PyAV from its wheel.":
        'O PyAV desta instalação não tem codificador H.264 (libx264); reinstale o PyAV a partir do seu wheel.',
    'The stretch {a}-{b} is not within the recording (00:00.0-{length_s}); give a start before the end, inside the recording.':
        'O troço {a}-{b} não está dentro da gravação (00:00.0-{length_s}); indique um início antes do fim, dentro da gravação.',
    'The recording {file_path} cannot be read; is the file still where it was imported from?':
        'Não é possível ler a gravação {file_path}; o ficheiro ainda está no local de onde foi importado?',
    'Video export needs the PyAV package; reinstall clinic_app (bash installer/setup.sh).':
        'A exportação de vídeo precisa do pacote PyAV; reinstale o clinic_app (bash installer/setup.sh).',
    '{done} of {total}':
        '{done} de {total}',
    'No frame of {file_path} could be read from {first} on.':
        'Não foi possível ler nenhuma imagem de {file_path} a partir de {first}.',
    # --- words and parts of sentences the core passes as fields ------------------------------
    ' The previous contents are in {safety}.': ' O conteúdo anterior está em {safety}.',
    'into {recording}': 'para {recording}',
    'as recording {recording}': 'como gravação {recording}',
    '{file} line {line}': '{file}, linha {line}',
    'Sample {number}': 'Amostra {number}',
    ' between {start} and {end}': ' entre {start} e {end}',
    'the start': 'o início',
    'today': 'hoje',
    'measurement date': 'data de medição',
    'session date': 'data da sessão',
    'notes': 'notas',
    'activity': 'atividade',
    'image width': 'largura da imagem',
    'image height': 'altura da imagem',
    'focal length': 'distância focal',
    'height': 'altura',
    'depth': 'profundidade',
    'box size': 'tamanho da caixa',
    'scale s': 'escala s',
    'the report': 'o relatório',
    'the video': 'o vídeo',
    'the export': 'a exportação',
    'the backup': 'a cópia de segurança',
    'the output': 'o ficheiro de saída',
    'the CSV of measures': 'o CSV das medidas',
    ' the file': ' o ficheiro',
    'session lists': 'as listas de sessões',
    'recording lists': 'as listas de gravações',
    'measures': 'as medidas',
    'measures and reports': 'as medidas e os relatórios',
    'render offscreen': 'desenhar fora do ecrã',
    'open a 3D window': 'abrir uma janela 3D',
    ' (it looks like centimetres: divide by 100)': ' (parece estar em centímetros: divida por 100)',
    'give the standing height in metres, e.g. 1.12': 'indique a altura de pé em metros, por exemplo, 1,12',
    'enter the standing height in metres (e.g. 1.12)': 'introduza a altura de pé em metros (por exemplo, 1,12)',
    "correct the person's recorded height (in metres)": 'corrija a altura registada da pessoa (em metros)',
    'a whole number': 'um número inteiro',
    'text in quotes': 'texto entre aspas',
    'A sample': 'Uma amostra',
    'its schema revision': 'a revisão do esquema',
    'floor points': 'pontos do chão',
    'posture not seen': 'postura não observada',
    '{posture} {share:.0%} of the time': '{posture} {share:.0%} do tempo',
    'standing': 'de pé',
    'sitting': 'sentado',
    'kneeling': 'de joelhos',
    "smallest at the common floor: {share:.0%} of the largest participant's upright size ({posture})": 'a mais pequena sobre o chão comum: {share:.0%} do tamanho de pé do maior participante ({posture})',
    'the adult beside the child: same posture in {agreement:.0%} of shared frames, feet in view {in_view:.0%}, {posture}': 'o adulto junto da criança: mesma postura em {agreement:.0%} das imagens partilhadas, pés visíveis {in_view:.0%}, {posture}',
    'seen in only {frames} frames': 'vista em apenas {frames} imagens',
    'suit colour on {share:.0%} of the torso, in {frames:.0%} of the frames': 'cor do fato em {share:.0%} do tronco, em {frames:.0%} das imagens',
    'only the child is registered; seen in {frames} frames, the most': 'só a criança está registada; vista em {frames} imagens, mais do que qualquer outra pessoa',
    'another participant ({posture})': 'outro participante ({posture})',
    'heights tried both ways on {frames} frames: cost {low:.2f} m against {high:.2f} m': 'alturas experimentadas nos dois sentidos em {frames} imagens: custo de {low:.2f} m contra {high:.2f} m',
    'the one participant besides the suit': 'o único participante além do fato',
    'the one participant left': 'o único participante restante',
}
